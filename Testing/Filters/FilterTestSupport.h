#pragma once
// What the filter's tests share: an observer that records error and warning
// messages, the density bump and its thin-lens law, and the bad-input
// contract (error named, outputs empty, input untouched).
#include "vtkSchlierenImageFilter.h"

#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include "DensityBump.h"
#include "schlieren/support/Constants.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace schlierentest {

using schlieren::kPi;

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

// array as the point array name of data, value at every point.
inline void AddPointArray(vtkDataSet* data, vtkDataArray* array, const char* name, double value) {
  array->SetName(name);
  array->SetNumberOfTuples(data->GetNumberOfPoints());
  array->Fill(value);
  data->GetPointData()->AddArray(array);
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

// The error messages of one update: the filter's own, and its executive's
// "returned failure" note (kept apart so that it does not count).
struct UpdateErrors {
  std::vector<std::string> Filter, Executive;
};

inline UpdateErrors UpdateCollectingErrors(vtkAlgorithm* f) {
  vtkNew<MessageObserver> errors;
  const unsigned long tag = f->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<MessageObserver> executiveErrors;
  const unsigned long executiveTag =
      f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, executiveErrors);
  f->Update();
  f->RemoveObserver(tag);
  f->GetExecutive()->RemoveObserver(executiveTag);
  return {errors->Messages, executiveErrors->Messages};
}

// A bad input is refused: the filter's error names the problem (every
// fragment), both outputs are empty, the watched input array is untouched.
inline void ExpectRefused(vtkSchlierenImageFilter* f, const std::vector<std::string>& fragments,
                          vtkDataArray* watched = nullptr) {
  const vtkMTimeType before = watched ? watched->GetMTime() : 0;
  const UpdateErrors errors = UpdateCollectingErrors(f);
  // The filter's own message must say it; the executive's failure note and
  // its information dump do not count.
  for (const std::string& fragment : fragments) {
    bool named = false;
    for (const std::string& m : errors.Filter) {
      named = named || m.find(fragment) != std::string::npos;
    }
    EXPECT_TRUE(named) << "error mentions '" << fragment << "'";
  }
  for (const auto* list : {&errors.Filter, &errors.Executive}) {
    for (std::string m : *list) {
      // vtkErrorMacro's text is "ERROR: In file, line n\nclass (address): message\n".
      const std::size_t at = m.find("): ");
      m = at == std::string::npos ? m : m.substr(at + 3);
      m.erase(m.find_last_not_of('\n') + 1);
      std::cout << "reported \"" << m.substr(0, 400) << "\"\n";
    }
  }
  EXPECT_FALSE(errors.Filter.empty()) << "the filter reported an error";
  for (int port = 0; port < 2; ++port) {
    vtkImageData* out = f->GetOutput(port);
    EXPECT_TRUE(out->GetNumberOfPoints() == 0 && out->GetPointData()->GetNumberOfArrays() == 0)
        << "output " << port << " empty";
  }
  EXPECT_TRUE(!watched || watched->GetMTime() == before) << "input unmodified";
}

// The point ids of hexahedron (i, j, k) of a block of points, in VTK's
// order; id(i, j, k) numbers the block's points.
template <class Id> std::array<vtkIdType, 8> hexCorners(const Id& id, int i, int j, int k) {
  return {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
}

} // namespace schlierentest
