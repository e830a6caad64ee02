#pragma once
// Progress and cancellation across the core boundary. The core calls report()
// only from the thread that started the work, so a VTK filter may forward it
// to UpdateProgress directly.
namespace schlieren {

class ProgressObserver {
public:
  virtual ~ProgressObserver() = default;
  // fraction in [0, 1]; return false to cancel the remaining work.
  virtual bool report(double fraction) = 0;
  // The stage now running, in a few words ("tracing the light", ...), for a
  // progress bar's label; the default ignores it.
  virtual void stage(const char* /*what*/) {}
};

} // namespace schlieren
