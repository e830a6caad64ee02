// The filter end to end on a Gaussian density bump: wall time (best of
// `repeats`) and the resident peak over the input's, per grid point.
//   schlieren_filter_benchmark N WIDTH[xHEIGHT] ACCURACY [SUBDIVISION STEP] [film|both|abortT]
//                              [repeats]
// ACCURACY: draft, standard, reference or custom (then SUBDIVISION and STEP,
// in cells). film: only output 0 is read (a consumer on port 0); both: a
// consumer on each port; abortT: the user aborts T seconds after the render
// starts (from another thread, as a GUI would), and the time from the abort
// to the filter's return is reported.
#include "vtkSchlierenImageFilter.h"

#include "DensityBump.h"

#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPassThrough.h"
#include "vtkPointData.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

namespace {

double StatusMB(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      return std::atof(line.c_str() + std::string(key).size() + 1) / 1024.0;
    }
  }
  return 0;
}

void ResetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

// rho = 1.2 + 2 exp(-r^2 / (2 s^2)) kg/m^3 on N^3 points over +-20 mm, s = 5 mm.
vtkNew<vtkImageData> Volume(int n) {
  vtkNew<vtkImageData> image;
  const double h = 40e-3 / (n - 1);
  const schlierentest::Bump bump;
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(-20e-3, -20e-3, -20e-3);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(vtkIdType(n) * n * n);
  float* p = rho->GetPointer(0);
  for (vtkIdType k = 0; k < n; ++k) {
    for (vtkIdType j = 0; j < n; ++j) {
      for (vtkIdType i = 0; i < n; ++i) {
        const double x = -20e-3 + i * h, y = -20e-3 + j * h, z = -20e-3 + k * h;
        *p++ = static_cast<float>(bump.Rho0 + bump.Excess(x * x + y * y + z * z));
      }
    }
  }
  image->GetPointData()->AddArray(rho);
  return image;
}

// When the filter's progress first reaches 0.1: the medium is built and the
// render starts (RenderThrough's first report).
struct BuildClock : vtkCommand {
  static BuildClock* New() { return new BuildClock; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    const auto now = std::chrono::steady_clock::now();
    const double p = data ? *static_cast<double*>(data) : -1;
    if (!this->Seen && p >= 0.1) {
      this->Seen = true;
      this->At = now;
    }
    // The longest stretch without a progress event (a poll for an abort).
    const double gap = std::chrono::duration<double>(now - this->Last).count();
    if (this->Polls++ > 0 && gap > this->LongestGap) {
      this->LongestGap = gap;
      this->GapFrom = this->LastProgress;
      this->GapTo = p;
    }
    this->Last = now;
    this->LastProgress = p;
  }
  bool Seen = false;
  std::chrono::steady_clock::time_point At, Last;
  long Polls = 0;
  double LongestGap = 0, GapFrom = 0, GapTo = 0, LastProgress = 0;
};

} // namespace

int main(int argc, char* argv[]) {
  if (argc < 4) {
    std::cerr << "usage: schlieren_filter_benchmark N WIDTH draft|standard|reference|custom "
                 "[SUBDIVISION STEP] [film|both] [repeats]\n";
    return EXIT_FAILURE;
  }
  const int n = std::atoi(argv[1]), width = std::atoi(argv[2]);
  const char* by = std::strchr(argv[2], 'x');
  const int height = by ? std::atoi(by + 1) : width;
  const std::string accuracy = argv[3];
  int next = 4;
  vtkNew<vtkSchlierenImageFilter> f;
  if (accuracy == "custom") {
    f->SetAccuracyToCustom();
    f->SetBeamSubdivision(std::atoi(argv[next++]));
    f->SetStepSize(std::atof(argv[next++]));
  } else {
    f->SetAccuracy(accuracy == "draft" ? 0 : accuracy == "standard" ? 1 : 2);
  }
  const std::string ports = argc > next ? argv[next++] : "film";
  const int repeats = argc > next ? std::atoi(argv[next++]) : 3;
  const double before = StatusMB("VmRSS");
  vtkNew<vtkImageData> input = Volume(n);
  const double withInput = StatusMB("VmRSS");
  f->SetInputData(input);
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "rho");
  f->SetModeToShadowgraph();
  f->SetImageResolution(width, height);
  f->SetScreenDistance(0.5);
  vtkNew<vtkPassThrough> film, map;
  film->SetInputConnection(f->GetOutputPort(0));
  if (ports == "both") {
    map->SetInputConnection(f->GetOutputPort(1));
  }
  vtkNew<BuildClock> clock;
  f->AddObserver(vtkCommand::ProgressEvent, clock);
  const bool aborts = ports.rfind("abort", 0) == 0;
  const double abortAfter = aborts ? std::atof(ports.c_str() + 5) : 0.0;
  double best = INFINITY, build = INFINITY, peak = 0, slowestAbort = 0;
  for (int r = 0; r < repeats; ++r) {
    f->Modified();
    f->SetAbortExecute(0);
    ResetPeak();
    clock->Seen = false;
    clock->Polls = 0;
    clock->LongestGap = 0;
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<bool> returned{false};
    std::chrono::steady_clock::time_point abortedAt = t0;
    std::thread user;
    if (aborts) {
      user = std::thread([&] {
        const auto at = t0 + std::chrono::duration<double>(abortAfter);
        while (!returned.load() && std::chrono::steady_clock::now() < at) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        abortedAt = std::chrono::steady_clock::now();
        f->SetAbortExecute(1);
      });
    }
    film->Update();
    returned = true;
    if (aborts) {
      user.join();
      const double late =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - abortedAt).count();
      std::cout << "abort " << abortAfter << " s after the start: the filter returned " << late
                << " s later\n";
      slowestAbort = std::max(slowestAbort, late);
    } else {
      std::cout << "longest stretch without a progress event " << clock->LongestGap
                << " s, from progress " << clock->GapFrom << " to " << clock->GapTo << "\n";
    }
    if (ports == "both") {
      map->Update();
    }
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    build = std::min(build, std::chrono::duration<double>(clock->At - t0).count());
    peak = std::max(peak, StatusMB("VmHWM"));
  }
  if (aborts) {
    std::cout << n << "^3, " << width << " x " << height << ", " << accuracy
              << ": the slowest return after an abort " << slowestAbort << " s\n";
    return EXIT_SUCCESS;
  }
  const double points = double(n) * n * n;
  std::cout << n << "^3, " << width << "^2, " << accuracy << ", " << ports << ": best of "
            << repeats << " " << best << " s (index and medium " << build << " s); input "
            << withInput - before << " MB, peak " << peak << " MB, above the input "
            << (peak - withInput) << " MB = " << (peak - withInput) * 1048576.0 / points
            << " B/point; map "
            << (f->GetOutput(1)->GetPointData()->GetArray("Deflection") ? "made" : "not made")
            << "\n";
  return EXIT_SUCCESS;
}
