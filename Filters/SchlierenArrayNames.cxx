#include "SchlierenArrayNames.h"

#include "vtkSchlierenImageFilter.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkPointData.h"

#include <cctype>
#include <vector>

namespace schlierenvtk {

namespace {

// Lower case, without '_', '-' or spaces: "Static_Pressure" -> "staticpressure".
std::string Normalised(const char* name) {
  std::string out;
  for (const char* c = name; c && *c; ++c) {
    if (*c != '_' && *c != '-' && *c != ' ') {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
    }
  }
  return out;
}

// What solvers and readers call each quantity (OpenFOAM, Fluent, SU2, CGNS,
// Exodus), normalised; the first is the most common.
const std::vector<std::string>& Candidates(Quantity quantity) {
  static const std::vector<std::string> density = {"rho", "density", "dens", "rhomean",
                                                   "densitymean"};
  static const std::vector<std::string> pressure = {
      "p", "pressure", "pres", "press", "pabs", "absolutepressure", "staticpressure", "pmean"};
  static const std::vector<std::string> temperature = {"t", "temperature", "temp",
                                                       "statictemperature", "tmean"};
  switch (quantity) {
  case Quantity::Density:
    return density;
  case Quantity::Pressure:
    return pressure;
  default:
    return temperature;
  }
}

vtkDataArray* FindIn(vtkDataSetAttributes* attributes, Quantity quantity) {
  // In the candidates' order: "rho" before "density" if both are there.
  for (const std::string& candidate : Candidates(quantity)) {
    for (int i = 0; i < attributes->GetNumberOfArrays(); ++i) {
      vtkDataArray* array = attributes->GetArray(i);
      if (array && array->GetNumberOfComponents() == 1 &&
          Normalised(array->GetName()) == candidate) {
        return array;
      }
    }
  }
  return nullptr;
}

std::string Names(vtkDataSetAttributes* attributes) {
  std::string out;
  for (int i = 0; i < attributes->GetNumberOfArrays(); ++i) {
    const char* name = attributes->GetArrayName(i);
    if (name && std::string(name) != "vtkValidPointMask" &&
        std::string(name) != vtkDataSetAttributes::GhostArrayName()) {
      out += (out.empty() ? "" : ", ") + std::string(name);
    }
  }
  return out;
}

} // namespace

bool IsAutomatic(const char* name) {
  return !name || !*name || std::string(name) == vtkSchlierenImageFilter::GetAutomaticArrayName();
}

bool NamedLike(const char* name, Quantity quantity) {
  const std::string normalised = Normalised(name);
  for (const std::string& candidate : Candidates(quantity)) {
    if (normalised == candidate) {
      return true;
    }
  }
  return false;
}

std::string CandidateNames(Quantity quantity) {
  switch (quantity) {
  case Quantity::Density:
    return "rho, density, dens, rhoMean, densityMean; any case";
  case Quantity::Pressure:
    return "p, pressure, pres, press, pAbs, absolute_pressure, static_pressure, pMean; any case";
  default:
    return "T, temperature, temp, static_temperature, TMean; any case";
  }
}

vtkDataArray* FindByName(vtkDataSet* input, Quantity quantity, int& association) {
  const bool given = association == vtkDataObject::FIELD_ASSOCIATION_POINTS ||
                     association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  // An unstructured mesh's cell values are the solver's own (a reader's
  // point data is its interpolation, per processor for a decomposed case),
  // and a mesh one cell thick has its points on two planes, too few for the
  // reconstruction's quadratics: its cell data first.
  const bool cellsFirst = input->IsA("vtkUnstructuredGrid") != 0;
  const int order[2] = {cellsFirst ? vtkDataObject::FIELD_ASSOCIATION_CELLS
                                   : vtkDataObject::FIELD_ASSOCIATION_POINTS,
                        cellsFirst ? vtkDataObject::FIELD_ASSOCIATION_POINTS
                                   : vtkDataObject::FIELD_ASSOCIATION_CELLS};
  for (int where : order) {
    if (given && where != association) {
      continue;
    }
    vtkDataSetAttributes* attributes =
        where == vtkDataObject::FIELD_ASSOCIATION_POINTS
            ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
            : static_cast<vtkDataSetAttributes*>(input->GetCellData());
    if (vtkDataArray* array = FindIn(attributes, quantity)) {
      association = where;
      return array;
    }
  }
  return nullptr;
}

std::string ListArrays(vtkDataSet* input) {
  const std::string points = Names(input->GetPointData()), cells = Names(input->GetCellData());
  std::string out;
  if (!points.empty()) {
    out = points + " (point data)";
  }
  if (!cells.empty()) {
    out += (out.empty() ? "" : "; ") + cells + " (cell data)";
  }
  return out.empty() ? "none" : out;
}

} // namespace schlierenvtk
