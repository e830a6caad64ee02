#pragma once
// What makes an AMR hierarchy unfit to render as one scene, checked before
// its grids become leaves of the composite route (SchlierenScatteredInput.h):
// a level of no grids, a level whose spacing is not its parent's divided by
// the declared ratio, a block outside the coarser level's blocks. Each would
// otherwise leave a hole (coarse cells blanked under a missing or misplaced
// fine grid), taken for a solid body, or blend two levels. Internal to the
// filter.
#include <string>

class vtkDataObject;

namespace schlierenvtk {

// Empty when `input` is no AMR or a sound one; else what is wrong, naming
// the level and block and what to fix. heldElsewhere: blocks without a grid
// are other ranks' (each rank then checks the grids it holds).
std::string AMRProblem(vtkDataObject* input, bool heldElsewhere = false);

} // namespace schlierenvtk
