#pragma once
// The input arrays found by name: a Density, Pressure or Temperature left
// unset, empty or "Automatic" takes the array named like that quantity (rho,
// p, T, ...), never another one; the error lists what the input holds.
// Internal to the filter.
#include <string>

class vtkDataArray;
class vtkDataSet;

namespace schlierenvtk {

enum class Quantity { Density, Pressure, Temperature };

// Whether a selected name asks for the lookup: null, empty or
// vtkSchlierenImageFilter::GetAutomaticArrayName().
bool IsAutomatic(const char* name);

// Whether an array's name reads as the quantity: case, '_', '-' and spaces
// aside, one of CandidateNames(quantity).
bool NamedLike(const char* name, Quantity quantity);

// The names tried, for messages: "rho, density, ...".
std::string CandidateNames(Quantity quantity);

// The first 1-component array named like the quantity: in `association`'s
// data when that is point or cell data (and it is set), else in point data,
// then cell data (cell data first on a vtkUnstructuredGrid); association set
// to where it was found. Null if none.
vtkDataArray* FindByName(vtkDataSet* input, Quantity quantity, int& association);

// The input's arrays for messages: "p, T, U (point data); rho (cell data)".
std::string ListArrays(vtkDataSet* input);

} // namespace schlierenvtk
