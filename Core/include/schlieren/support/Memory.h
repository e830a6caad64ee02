#pragma once
// What this machine can hold, for checks that refuse work before it starts
// rather than letting an allocation fail halfway.
#include <string>

namespace schlieren {

// Physical memory in bytes; 0 when the system does not say.
double physicalMemoryBytes();

// What this process may allocate: physical memory, or less where its address
// space or data segment is capped (ulimit -v, -d: a batch system's limit);
// 0 when the system says nothing.
double processMemoryBytes();

// What a render may plan to hold: processMemoryBytes, or SCHLIEREN_MEMORY_BUDGET
// where that is set and smaller; 0 when neither says.
double memoryAllowanceBytes();

// Throws InvalidInput naming `what` and both amounts when `bytes` exceeds 80 %
// of what this process may allocate, or SCHLIEREN_MEMORY_BUDGET.
void checkMemory(double bytes, const std::string& what);

// For a std::bad_alloc caught at an entry point: throws InvalidInput saying
// what was being allocated and about how much.
[[noreturn]] void throwOutOfMemory(const std::string& what, double bytes);

} // namespace schlieren
