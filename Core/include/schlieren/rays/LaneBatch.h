#pragma once
// Lanes::stepOnce for a medium with sampleMany: the lanes' states held as
// structure of arrays, so that the RK4 stages, the ray equation and the
// medium's lookups all run across rays, kBatch lanes per loop. Every loop
// runs over all kBatch lanes with the same operations (lanes past count copy
// lane 0 and are dropped): a ray's result never depends on its lane or on the
// other rays of its batch. Included by Integrators.h.
#include <cmath>

namespace schlieren {

template <RaySystem S, class M> struct BatchLanes {
  static constexpr int N = kBatch;

  struct State {
    alignas(64) double rx[N], ry[N], rz[N], dx[N], dy[N], dz[N], opl[N];
  };

  static void load(const OdeState* y, int count, State& s) {
    for (int k = 0; k < N; ++k) {
      const OdeState& q = y[k < count ? k : 0];
      s.rx[k] = q.r.x, s.ry[k] = q.r.y, s.rz[k] = q.r.z;
      s.dx[k] = q.d.x, s.dy[k] = q.d.y, s.dz[k] = q.d.z;
      s.opl[k] = q.opl;
    }
  }

  // The medium at y's positions, in one call.
  static void sample(const M& m, const State& y, int count, SampleBatch& s) {
    PointBatch p;
    for (int i = 0; i < N; ++i)
      p.x[i] = y.rx[i], p.y[i] = y.ry[i], p.z[i] = y.rz[i];
    m.sampleMany(p, count, s);
  }

  // The start samples: those the cache lacks taken in one call, then all
  // read from it.
  static void startSamples(const M& m, const State& y, int count, LaneSamples& cache,
                           SampleBatch& s) {
    PointBatch p;
    int missing[N], nm = 0;
    for (int i = 0; i < count; ++i)
      if (!cache.have[i]) {
        p.x[nm] = y.rx[i], p.y[nm] = y.ry[i], p.z[nm] = y.rz[i];
        missing[nm++] = i;
      }
    if (nm > 0) {
      for (int j = nm; j < N; ++j)
        p.x[j] = p.x[0], p.y[j] = p.y[0], p.z[j] = p.z[0];
      SampleBatch t;
      m.sampleMany(p, nm, t);
      for (int j = 0; j < nm; ++j) {
        cache.start[missing[j]] = {t.n[j], {t.gx[j], t.gy[j], t.gz[j]}};
        cache.have[missing[j]] = true;
      }
    }
    for (int i = 0; i < count; ++i) {
      const MediumSample& q = cache.start[i];
      s.n[i] = q.n, s.gx[i] = q.grad.x, s.gy[i] = q.grad.y, s.gz[i] = q.grad.z;
    }
  }

  // k = f(y) for all lanes, the medium sampled at y's positions in one call.
  static void rate(const M& m, const State& y, int count, State& k) {
    SampleBatch s;
    sample(m, y, count, s);
    rateFrom(s, y, count, k);
  }

  // k = f(y) from the samples s of lanes [0, count).
  static void rateFrom(SampleBatch& s, const State& y, int count, State& k) {
    for (int i = count; i < N; ++i) // lanes past count: lane 0's sample
      s.n[i] = s.n[0], s.gx[i] = s.gx[0], s.gy[i] = s.gy[0], s.gz[i] = s.gz[0];
    for (int i = 0; i < N; ++i) {
      const double inv = 1.0 / s.n[i];
      if constexpr (S == RaySystem::UnitDirection) {
        const double gw = s.gx[i] * y.dx[i] + s.gy[i] * y.dy[i] + s.gz[i] * y.dz[i];
        k.rx[i] = y.dx[i], k.ry[i] = y.dy[i], k.rz[i] = y.dz[i];
        k.dx[i] = (s.gx[i] - gw * y.dx[i]) * inv;
        k.dy[i] = (s.gy[i] - gw * y.dy[i]) * inv;
        k.dz[i] = (s.gz[i] - gw * y.dz[i]) * inv;
      } else {
        k.rx[i] = y.dx[i] * inv, k.ry[i] = y.dy[i] * inv, k.rz[i] = y.dz[i] * inv;
        k.dx[i] = s.gx[i], k.dy[i] = s.gy[i], k.dz[i] = s.gz[i];
      }
      k.opl[i] = s.n[i];
    }
  }

  // out = y + c h k, lane by lane.
  static void axpy(const State& y, double c, const double* h, const State& k, State& out) {
    for (int i = 0; i < N; ++i) {
      const double a = c * h[i];
      out.rx[i] = y.rx[i] + a * k.rx[i], out.ry[i] = y.ry[i] + a * k.ry[i];
      out.rz[i] = y.rz[i] + a * k.rz[i], out.dx[i] = y.dx[i] + a * k.dx[i];
      out.dy[i] = y.dy[i] + a * k.dy[i], out.dz[i] = y.dz[i] + a * k.dz[i];
      out.opl[i] = y.opl[i] + a * k.opl[i];
    }
  }

  static void stepOnce(const M& m, StepScheme sch, const OdeState* y0, const double* h0,
                       OdeState* out, int count, double* err, LaneSamples* cache) {
    State y, k1, k2, k3, k4, t, o;
    load(y0, count, y);
    alignas(64) double h[N];
    for (int i = 0; i < N; ++i)
      h[i] = h0[i < count ? i : 0];
    if (cache) {
      SampleBatch s;
      startSamples(m, y, count, *cache, s);
      rateFrom(s, y, count, k1);
    } else {
      rate(m, y, count, k1);
    }
    if (sch == StepScheme::ForwardEuler) {
      axpy(y, 1.0, h, k1, o);
    } else {
      axpy(y, 0.5, h, k1, t);
      rate(m, t, count, k2);
      axpy(y, 0.5, h, k2, t);
      rate(m, t, count, k3);
      axpy(y, 1.0, h, k3, t);
      rate(m, t, count, k4);
      double* const ys[7] = {y.rx, y.ry, y.rz, y.dx, y.dy, y.dz, y.opl};
      const double* const a[7] = {k1.rx, k1.ry, k1.rz, k1.dx, k1.dy, k1.dz, k1.opl};
      const double* const b[7] = {k2.rx, k2.ry, k2.rz, k2.dx, k2.dy, k2.dz, k2.opl};
      const double* const c[7] = {k3.rx, k3.ry, k3.rz, k3.dx, k3.dy, k3.dz, k3.opl};
      const double* const d[7] = {k4.rx, k4.ry, k4.rz, k4.dx, k4.dy, k4.dz, k4.opl};
      double* const os[7] = {o.rx, o.ry, o.rz, o.dx, o.dy, o.dz, o.opl};
      for (int q = 0; q < 7; ++q)
        for (int i = 0; i < N; ++i)
          os[q][i] = ys[q][i] + h[i] / 6.0 * (a[q][i] + 2.0 * (b[q][i] + c[q][i]) + d[q][i]);
      if (err) {
        State k5;
        SampleBatch s;
        sample(m, o, count, s);
        if (cache)
          for (int i = 0; i < count; ++i)
            cache->end[i] = {s.n[i], {s.gx[i], s.gy[i], s.gz[i]}};
        rateFrom(s, o, count, k5);
        for (int i = 0; i < count; ++i) {
          const Vec3 e{k4.dx[i] - k5.dx[i], k4.dy[i] - k5.dy[i], k4.dz[i] - k5.dz[i]};
          err[i] = std::fabs(h[i]) / 6.0 * length(e);
        }
      }
    }
    if constexpr (S == RaySystem::UnitDirection)
      for (int i = 0; i < N; ++i) {
        const double inv =
            1.0 / std::sqrt(o.dx[i] * o.dx[i] + o.dy[i] * o.dy[i] + o.dz[i] * o.dz[i]);
        o.dx[i] *= inv, o.dy[i] *= inv, o.dz[i] *= inv;
      }
    for (int i = 0; i < count; ++i)
      out[i] = {{o.rx[i], o.ry[i], o.rz[i]}, {o.dx[i], o.dy[i], o.dz[i]}, o.opl[i]};
  }
};

} // namespace schlieren
