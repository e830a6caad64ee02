#include "Harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace bench {

Errors compare(const std::vector<double>& image, const Reference& ref) {
  if (image.size() != ref.value.size()) throw std::runtime_error("compare: image sizes differ");
  double sum = 0, worst = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < image.size(); ++k) {
    if (!ref.mask.empty() && !ref.mask[k]) continue;
    const double e = std::fabs(image[k] - ref.value[k]);
    sum += e * e;
    worst = std::max(worst, e);
    ++count;
  }
  if (count == 0) throw std::runtime_error("compare: empty mask");
  return {std::sqrt(sum / double(count)) / ref.background, worst / ref.background};
}

namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// A field of /proc/self/status in MB (0 where unavailable).
double statusMB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.compare(0, k.size(), k) == 0) return std::stod(line.substr(k.size())) / 1024.0;
  return 0;
}

void resetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5"; // resets VmHWM to the current resident size (Linux >= 4.0)
}

} // namespace

Meter::Meter() {
  resetPeak();
  rss0_ = statusMB("VmRSS");
  cpu0_ = cpuSeconds();
  wall0_ = wallSeconds();
}

Usage Meter::stop() const {
  Usage u;
  u.wall = wallSeconds() - wall0_;
  u.cpu = cpuSeconds() - cpu0_;
  u.peakMB = statusMB("VmHWM");
  u.extraMB = std::max(0.0, u.peakMB - rss0_);
  return u;
}

namespace detail {

const double* gaussNodes(int n) {
  static const double x4[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
  static const double x6[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                               0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
  static const double x8[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                               0.7966664774136267,  0.9602898564975363};
  if (n == 4) return x4;
  if (n == 6) return x6;
  if (n == 8) return x8;
  throw std::invalid_argument("gaussNodes: n must be 4, 6 or 8");
}

const double* gaussWeights(int n) {
  static const double w4[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                               0.3478548451374538};
  static const double w6[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                               0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  static const double w8[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  if (n == 4) return w4;
  if (n == 6) return w6;
  if (n == 8) return w8;
  throw std::invalid_argument("gaussWeights: n must be 4, 6 or 8");
}

} // namespace detail

void writeCsv(const std::string& path, const std::vector<Row>& rows) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "scene,mode,family,method,width,height,settings,wall_s,cpu_s,peak_mb,extra_mb,"
         "ray_steps,rays,rms_error,max_error,build_s,bytes_per_point\n";
  for (const Row& r : rows) {
    std::ostringstream line;
    line << r.scene << ',' << r.mode << ',' << r.family << ',' << r.method << ',' << r.width << ','
         << r.height << ",\"" << r.settings << "\"," << std::setprecision(4) << r.use.wall << ','
         << r.use.cpu << ',' << std::setprecision(5) << r.use.peakMB << ',' << r.use.extraMB << ','
         << r.steps << ',' << r.rays << ',' << std::setprecision(4) << r.err.rms << ',' << r.err.max
         << ',';
    if (r.buildSeconds >= 0)
      line << r.buildSeconds << ',' << r.bytesPerPoint;
    else
      line << ',';
    line << '\n';
    out << line.str();
  }
}

} // namespace bench
