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

// The part [begin, end] of `parent`'s progress (not null) that one piece of
// work fills.
class ProgressPart : public ProgressObserver {
public:
  ProgressPart(ProgressObserver* parent, double begin, double end)
      : parent_(parent), begin_(begin), end_(end) {}
  bool report(double f) override { return parent_->report(begin_ + f * (end_ - begin_)); }
  void stage(const char* what) override { parent_->stage(what); }

private:
  ProgressObserver* parent_;
  double begin_, end_;
};

} // namespace schlieren
