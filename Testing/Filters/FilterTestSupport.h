#pragma once
// What the filter's test executables share: checks that count failures, an
// observer that records error and warning messages, the Gaussian bump and its
// thin-lens law, and the bad-input contract (error named, outputs empty,
// input untouched).
#include "vtkSchlierenImageFilter.h"

#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include "schlieren/support/Constants.h"

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace schlierentest {

inline int failures = 0;
using schlieren::kPi;

inline void Check(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    std::cerr << "FAILED: " << what << "\n";
  }
}

inline bool Near(double a, double b, double tol) {
  return std::fabs(a - b) <= tol;
}

// Records the messages of one event (errors or warnings) instead of printing them.
class MessageObserver : public vtkCommand {
public:
  static MessageObserver* New() { return new MessageObserver; }
  void Execute(vtkObject*, unsigned long, void* callData) override {
    this->Messages.emplace_back(callData ? static_cast<const char*>(callData) : "");
  }
  bool Saw(const std::string& fragment) const {
    for (const std::string& m : this->Messages) {
      if (m.find(fragment) != std::string::npos) {
        return true;
      }
    }
    return false;
  }
  std::vector<std::string> Messages;
};

// rho = rho0 + D exp(-|r - c|^2 / (2 s^2)), SI units.
struct Bump {
  double Rho0 = 1.2;            // kg/m^3
  double D = 2.0;               // kg/m^3
  double S = 5e-3;              // m
  double Centre[3] = {0, 0, 0}; // m
  double At(const double p[3]) const {
    double r2 = 0;
    for (int a = 0; a < 3; ++a) {
      r2 += (p[a] - this->Centre[a]) * (p[a] - this->Centre[a]);
    }
    return this->D * std::exp(-r2 / (2 * this->S * this->S));
  }
};

// `bump` as the point array "rho" (of Array's type) on an n^3 grid over
// +-half (m) on each axis.
template <class Array>
vtkSmartPointer<vtkImageData> BumpVolume(int n, double half, const Bump& bump = {}) {
  const double h = 2 * half / (n - 1);
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(-half, -half, -half);
  vtkNew<Array> rho;
  rho->SetName("rho");
  rho->SetNumberOfTuples(vtkIdType(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i, ++id) {
        const double p[3] = {-half + i * h, -half + j * h, -half + k * h};
        rho->SetValue(id, static_cast<typename Array::ValueType>(bump.Rho0 + bump.At(p)));
      }
    }
  }
  image->GetPointData()->AddArray(rho);
  return image;
}

// Centre irradiance of a thin Gaussian lens seen at screenDistance:
// 1 / (1 - L Phi0 / s^2)^2.
inline double ThinLensCentre(double k, const Bump& b, double screenDistance) {
  const double nInf = 1 + k * b.Rho0;
  const double phi0 = k * b.D * std::sqrt(2 * kPi) * b.S / nInf;
  const double g = 1 - screenDistance * phi0 / (b.S * b.S);
  return 1 / (g * g);
}

inline vtkFloatArray* Irradiance(vtkImageData* film) {
  return vtkFloatArray::SafeDownCast(film->GetPointData()->GetArray("Irradiance"));
}

// Irradiance at the pixel whose centre is nearest the world point.
inline double PixelAt(vtkImageData* film, const double world[3]) {
  const vtkIdType id = film->FindPoint(const_cast<double*>(world));
  return id < 0 ? std::nan("") : Irradiance(film)->GetValue(id);
}

// A bad input: the error names the problem, both outputs are empty, the
// watched input array is untouched.
inline void ExpectError(vtkSchlierenImageFilter* f, vtkDataArray* watched,
                        const std::vector<std::string>& fragments, const std::string& label) {
  vtkNew<MessageObserver> errors;
  f->AddObserver(vtkCommand::ErrorEvent, errors);
  // The executive's own "returned failure" note is expected: keep it quiet.
  vtkNew<MessageObserver> executiveErrors;
  f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, executiveErrors);
  const vtkMTimeType before = watched ? watched->GetMTime() : 0;
  f->Update();
  // The filter's own message must say it; the executive's failure note and
  // its information dump do not count.
  for (const std::string& fragment : fragments) {
    Check(errors->Saw(fragment), label + ": error mentions '" + fragment + "'");
  }
  for (const auto* list : {&errors->Messages, &executiveErrors->Messages}) {
    for (std::string m : *list) {
      // vtkErrorMacro's text is "ERROR: In file, line n\nclass (address): message\n".
      const std::size_t at = m.find("): ");
      m = at == std::string::npos ? m : m.substr(at + 3);
      m.erase(m.find_last_not_of('\n') + 1);
      std::cout << label << ": reported \"" << m.substr(0, 400) << "\"\n";
    }
  }
  Check(!errors->Messages.empty(), label + ": the filter reported an error");
  for (int port = 0; port < 2; ++port) {
    vtkImageData* out = f->GetOutput(port);
    Check(out->GetNumberOfPoints() == 0 && out->GetPointData()->GetNumberOfArrays() == 0,
          label + ": output " + std::to_string(port) + " empty");
  }
  Check(!watched || watched->GetMTime() == before, label + ": input unmodified");
}

} // namespace schlierentest
