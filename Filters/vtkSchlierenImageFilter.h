/**
 * @class   vtkSchlierenImageFilter
 * @brief   shadowgraph or schlieren image of a refractive flow, as an optical bench records it
 *
 * vtkSchlierenImageFilter takes a volume holding a flow's state (point or cell
 * data) and produces the image that collimated light passing through it
 * forms on a film plane: directly (SHADOWGRAPH), or after a schlieren head
 * focuses it onto a knife edge or stop (SCHLIEREN). The physics lives in the
 * schlieren core library; this class only translates VTK data and settings to
 * it and back.
 *
 * Refractive index. n = 1 + rho sum_k Y_k K_k(lambda) (Gladstone-Dale), with
 * rho the array selected by SetInputArrayToProcess(0, ...) (1 component, any
 * numeric type; unset, "" or "Automatic": the array named like a density, rho
 * or density in any case, see GetAutomaticArrayName) and Y_k the mass-fraction
 * arrays named with AddMassFractionArray() (same association as the density;
 * each name resolves to a species: "Y_CH4", "CH4", "Y(CH4)",
 * "MassFraction_CH4"). Without mass fractions n = 1 + K rho, with
 * K = GladstoneDaleCoefficient, where the default 0 means "the coefficient of
 * standard dry air at Wavelength". With DensitySource IDEAL_GAS, rho comes
 * from pressure and temperature instead (see SetDensitySource). Outside the
 * volume the index is uniform: the mean of n over the samples on the volume's
 * six boundary faces.
 *
 * Grids. A vtkImageData (axis-aligned) or an evenly spaced vtkRectilinearGrid
 * is splined as a uniform grid; a vtkStructuredGrid or an unevenly spaced
 * vtkRectilinearGrid through logical space (cubic splines of n and of the
 * coordinates, Newton location, grad n = J^-T dn/dxi), where Gradient and
 * Upsampling do not apply. Points a resampling marks vtkValidPointMask = 0
 * get a smooth continuation of the valid field (not opacity). Any other
 * dataset (a vtkUnstructuredGrid with linear cells or polyhedra) and any
 * composite (vtkMultiBlockDataSet, vtkPartitionedDataSet(Collection)) is one
 * scene: the samples of every volumetric leaf (surface leaves are left out,
 * blanked cells take no part) are reconstructed on a lattice by moving least
 * squares (SetReconstructionSpacing), and the gaps no cell fills may be solid
 * bodies that stop light (SetSolidBodies). A composite holding a single
 * structured grid is traced as that grid.
 *
 * Units. The core works in SI metres. Dataset coordinates are multiplied by
 * LengthScale (metres per dataset unit) on the way in and divided by it on the
 * way out, so the outputs lie in dataset units. ScreenDistance and Wavelength
 * are in metres, GladstoneDaleCoefficient in m^3/kg, density in kg/m^3.
 * StepSize is in cells along the ray: on a uniform grid of spacings h_a a
 * ray of direction d steps StepSize / max_a(|d_a| / h_a) * LengthScale metres
 * (cells of the axis it crosses fastest). The schlieren bench's lengths (FocalLength, SourceSize,
 * stop diameters, lens geometry) are in metres; KnifeEdgeAngle in degrees.
 *
 * Schlieren. After the volume the light meets a schlieren head of focal length
 * f2 (FocalLength) whose axis is the image window's centre; in its focal plane
 * sit the image of an extended source (a slit or a circle, SourceSize high)
 * and a cutoff. A knife edge covers the fraction Cutoff of the undisturbed
 * source image; at KnifeEdgeAngle a (degrees from the image u axis) it covers
 * the side towards -(-sin a, cos a): at 0 the edge runs along u and blocks
 * from -v, so light deflected towards +v brightens; at 90 it runs along v and
 * blocks from +u, so light deflected towards -u brightens. A deflection eps
 * moves the source image by f2 eps, so with a slit the contrast
 * I / I_background - 1 is f2 (eps . normal) / a, with a = (1 - Cutoff) *
 * SourceSize the unblocked height, until it saturates at -1 (all blocked) or
 * Cutoff / (1 - Cutoff) (all open). A circular stop (dark field) blocks the
 * undisturbed light entirely; an annular stop blocks a ring around it. The
 * camera is focused ScreenDistance from the volume's mid-plane, so the default
 * 0 focuses it on the mid-plane. Irradiance stays normalised to the
 * unobstructed undisturbed light: behind a knife edge with a slit the
 * undisturbed background is 1 - Cutoff.
 *
 * Accuracy. DRAFT, STANDARD (the default) and REFERENCE fix the numerics:
 * RK4 on the unit-direction system with adaptive steps (direction-error
 * tolerance 1e-5, 1e-7 and 1e-9 rad over the volume's diagonal; first step
 * 2, 1 and 1 cells, longest 8, 1 and 1 where the spline's bricks allow,
 * ending on the spline's knot planes), 1, 2
 * and 4 beam-mesh vertices per pixel edge refined adaptively (to an estimated
 * error of 0.1, 0.03 and 0.003 within 2, 1 and 2 levels), and 64, 256 and
 * 1024 directions for the sampled source. CUSTOM uses StepSize,
 * StepTolerance, LongestStep, BeamSubdivision, BeamRefinement (RefinementTolerance,
 * MaxRefinementLevels), Integrator, BFEC and SourceSamples instead, whose
 * defaults are STANDARD's: choosing CUSTOM changes no pixel until one is set.
 *
 * Output 0, the film-plane image: point array "Irradiance" (float, 1 where the
 * light is undisturbed and unobstructed). The image lies in world (dataset)
 * coordinates, one layer thick, on the focus plane: ScreenDistance (along the
 * light) from the volume's mid-plane. Pixel (i, j) images the focus-plane point at
 * u = origin_u + i spacing_u, v = origin_v + j spacing_v, where the image axes
 * (u, v) do not depend on the sign of the view direction:
 *
 *   view  +-X: u = y, v = z, extent [0,0] x [0,w-1] x [0,h-1]
 *   view  +-Y: u = z, v = x, extent [0,h-1] x [0,0] x [0,w-1]
 *   view  +-Z: u = x, v = y, extent [0,w-1] x [0,h-1] x [0,0]
 *
 * (w, h) = ImageResolution, as resolved for square pixels where a side is 0. A -axis view is thus
 * the mirror image of what a camera looking along the light would see. The image window is the
 * volume's bounds projected along the view, or ImageWindow, split into w x h pixels whose centres
 * are the image points. With FilmPlane XY_PLANE both outputs lie in the x-y plane instead (u along
 * x, v along y, z = 0).
 *
 * Its active scalars "Grey8" (unsigned char) are the picture: Irradiance over
 * GreyRange (below) as 0 .. 255, held there, which image writers take. With
 * Sensor CAMERA the film also carries "Counts" (then its active scalars, and
 * Grey8 their full scale as 0 .. 255), what a camera records from the
 * irradiance (see SetSensor).
 *
 * Its field data "PowerBudget" (1 tuple, 6 components: Source, Sensed,
 * Outside, Blocked, Lost, Failed, in units of source irradiance x m^2) says
 * where the light went: Sensed on the film, Outside the window, Blocked by a
 * cutoff, Lost outside the lens aperture, Failed traces; the last five add up
 * to Source. Its field data "GreyRange" (2 values) is the range of the film's
 * scalars that puts undisturbed light at mid-grey: 0 .. 2 x the undisturbed
 * irradiance (1 for a shadowgraph, 1 - Cutoff behind a knife edge; 0 .. 1 for
 * a dark field), or the counts' full scale.
 *
 * For vtkRectilinearGrid and vtkStructuredGrid inputs the bounds are known
 * only with the points, so RequestInformation announces the outputs' origin
 * and spacing in index units; the data objects carry the real placement.
 *
 * Output 1, the source-plane map, on the same pixel grid in the plane where the
 * light enters the volume: "Deflection" (2 components, rad: towards +u and +v)
 * and "OpticalPathDifference" (m, against undisturbed light) at the pixel
 * centres: the film's own vertex rays, interpolated linearly over the beams
 * (second order in the beam edge h, within h^2 / 2 of the map's largest second
 * derivative; a sampled source traces one ray per pixel centre instead). It is
 * made only when output 1 has a reader, is asked for, or on a plain Update();
 * otherwise it is left not generated and asking for it later renders again.
 *
 * Errors (missing or multi-component arrays, unknown species, non-finite or
 * negative density, non-positive index, more memory than the machine has, a
 * schlieren bench that cannot exist: a non-positive focal length, source size
 * or stop diameter, a Cutoff outside 0 .. 1, a thick lens that does not
 * converge light) are reported once with vtkErrorMacro and leave both outputs
 * empty, with GetErrorCode() vtkErrorCode::UserError (NoError after a render).
 * RequestData still returns 1, so that a pipeline runs the filter again once
 * the setting is fixed. The input is never modified.
 *
 * Parallel pipelines. A vtkImageData or an evenly spaced vtkRectilinearGrid
 * on as many ranks as the pipeline has pieces renders distributed: each rank
 * reads its share of the volume (and 24 ghost layers), the rays pass from
 * rank to rank, and rank 0 holds both outputs; the other ranks' are empty.
 * Curvilinear grids, Upsampling and the SPECTRAL gradient (not distributed
 * yet, with a warning that says so) ask for the whole input on every rank and
 * render on piece 0 only. A stretched rectilinear grid, found so on the
 * pieces, is read again as pieces with 48 or more ghost layers and traced
 * through its curvilinear pieces (decreasing axes and cell data: read again
 * whole and rendered on rank 0, with a warning). A vtkOverlappingAMR of cell
 * data is traced in pieces of its level 0: each block goes to the ranks whose
 * piece and ghosts it meets, and each rank traces its piece of the levels.
 *
 * @sa vtkImageSlab vtkResampleToImage
 */

#ifndef vtkSchlierenImageFilter_h
#define vtkSchlierenImageFilter_h

#include "SchlierenFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

#include <memory> // For the settings
#include <string> // For the mass-fraction array names
#include <vector> // For the mass-fraction array names

class vtkDataSet;
class vtkImageData;
class vtkRectilinearGrid;
class vtkStructuredGrid;
namespace schlieren {
struct Scene;
}
namespace schlierenvtk {
struct Pieces;
}

// The 2- and 4-component properties, declared as VTK's vector macros declare
// them (the wrappers and ParaView's XML call them so): Set(a, b[, c, d]),
// Set(const T[n]), const T* Get() and Get(T[n]).
#define SCHLIEREN_DECLARE_VECTOR(Name, Type, array, n)                                             \
  void Set##Name(const Type array[n]);                                                             \
  const Type* Get##Name() const;                                                                   \
  void Get##Name(Type array[n]) const
#define SCHLIEREN_DECLARE_VECTOR2(Name, Type, a, b, array)                                         \
  void Set##Name(Type a, Type b);                                                                  \
  SCHLIEREN_DECLARE_VECTOR(Name, Type, array, 2)
#define SCHLIEREN_DECLARE_VECTOR4(Name, Type, a, b, c, d, array)                                   \
  void Set##Name(Type a, Type b, Type c, Type d);                                                  \
  SCHLIEREN_DECLARE_VECTOR(Name, Type, array, 4)

class SCHLIERENFILTERS_EXPORT vtkSchlierenImageFilter : public vtkImageAlgorithm {
public:
  static vtkSchlierenImageFilter* New();
  // No ';' after the macro: it ends with an access specifier, and an empty
  // declaration there trips -Wpedantic.
  // clang-format off
  vtkTypeMacro(vtkSchlierenImageFilter, vtkImageAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;
  // clang-format on

  enum Modes { SHADOWGRAPH = 0, SCHLIEREN, INTERFEROMETRY, BACKGROUND_ORIENTED_SCHLIEREN };

  /**
   * The array name ("Automatic", the plugin's default) that, like an unset
   * or empty SetInputArrayToProcess(0 .. 2, ...), asks for the density,
   * pressure or temperature array by its name: rho, density, dens; p,
   * pressure, pres, absolute_pressure; T, temperature, temp (any case, '_'
   * aside; point data first, cell data first on a vtkUnstructuredGrid). None
   * fitting is an error that lists the input's
   * arrays: another quantity is never taken instead.
   */
  static const char* GetAutomaticArrayName() { return "Automatic"; }

  /**
   * Checks every setting against its range, as a render does first, without
   * rendering: the first one out of range, named with its range and value,
   * or an empty string. Limits that depend on the input (the launched mesh's
   * size, MaxRefinementLevels' bound, DotSize) are checked by the render.
   */
  std::string CheckSettings() const;

  /**
   * The project's version, "major.minor.patch", as the plugin announces it.
   */
  const char* GetVersion() const;

  enum AccuracyPresets { DRAFT = 0, STANDARD, REFERENCE, CUSTOM };

  enum CutoffShapes {
    NO_CUTOFF = 0, ///< nothing in the focal plane (only the lens aperture acts)
    KNIFE_EDGE,    ///< straight edge at KnifeEdgeAngle (the default)
    CIRCULAR_STOP, ///< opaque disc on the focal point: dark field
    ANNULAR_STOP,  ///< opaque ring between StopInnerDiameter and StopDiameter
    GRADED_FILTER, ///< transmission ramping linearly across GradedWidth
    COLOUR_WHEEL   ///< colour filter: hue from the deflection's direction (film array Colour)
  };

  enum SourceShapes { SLIT = 0, CIRCLE };

  enum SourceModels {
    ANALYTIC = 0, ///< one trace; exact passing fraction of each beam's shifted source image
    SAMPLED       ///< one trace per source direction (SourceSamples of them)
  };
  enum SourceDirectionsModes {
    TRACED = 0, ///< every direction of the SAMPLED source traced
    PERTURBED   ///< predicted from the centre's and the extreme tilts' traces
  };

  enum LensModels {
    IDEAL_LENS = 0, ///< paraxial: the focal-plane point is f2 times the ray's slope
    THICK_LENS      ///< two spherical glass surfaces, traced by Snell's law
  };

  enum ViewAxes { PLUS_X = 0, MINUS_X, PLUS_Y, MINUS_Y, PLUS_Z, MINUS_Z };

  enum Integrators {
    TAYLOR_RK4 = 0, ///< RK4 on the unit-direction system (the default)
    EULER_RK4       ///< RK4 on the classic optical-vector system
  };

  enum BeamRefinements {
    UNIFORM_BEAMS = 0, ///< the beam mesh as BeamSubdivision makes it
    ADAPTIVE_BEAMS     ///< refined where the estimated error exceeds RefinementTolerance
  };

  enum SamplingModes {
    BOX = 0, ///< exact pixel/triangle overlap area
    IMPULSE  ///< pixel centres only, for comparison
  };

  enum GradientMethods {
    SPLINE_DERIVATIVE = 0, ///< derivative of the spline of n
    FINITE_DIFFERENCE,     ///< splined 4th-order central differences
    SPECTRAL               ///< splined cosine-series derivatives (FFTW)
  };

  enum Sensors {
    IRRADIANCE = 0, ///< the film's irradiance alone
    CAMERA          ///< and the counts a camera records from it
  };

  enum FilmPlanes {
    FOCUS_PLANE = 0, ///< the outputs where they lie, in the volume's frame
    XY_PLANE         ///< u along x, v along y, at z = 0, for image writers
  };

  enum DensitySources {
    DENSITY_ARRAY = 0, ///< input array 0 is the density, kg/m^3
    IDEAL_GAS          ///< rho = p / (R T) from input arrays 1 (Pa) and 2 (K)
  };

  ///@{
  /**
   * Where the density comes from: DENSITY_ARRAY (the default; the array given
   * by SetInputArrayToProcess(0, ...), kg/m^3) or IDEAL_GAS: rho = p W / (R T)
   * with pressure p (Pa, plus BackgroundPressure) from
   * SetInputArrayToProcess(1, ...) and temperature T (K) from
   * SetInputArrayToProcess(2, ...); the mixture's molar mass W comes from the
   * mass fractions, or without them R / W = GasConstant.
   */
  void SetDensitySource(int value);
  int GetDensitySource() const;
  void SetDensitySourceToDensityArray() { this->SetDensitySource(DENSITY_ARRAY); }
  void SetDensitySourceToIdealGas() { this->SetDensitySource(IDEAL_GAS); }
  ///@}

  ///@{
  /**
   * Ideal gas: the specific gas constant R / W in J/(kg K) used when no mass
   * fractions are given. Default 287.05 (dry air).
   */
  void SetGasConstant(double value);
  double GetGasConstant() const;
  ///@}

  ///@{
  /**
   * Ideal gas: Pa added to the pressure array, for solvers that write gauge
   * pressure or an offset from a reference. Default 0.
   */
  void SetBackgroundPressure(double value);
  double GetBackgroundPressure() const;
  ///@}

  ///@{
  /**
   * Coefficients for species the built-in table lacks, or replacing its
   * values: entries "NAME K [W]" separated by ';' or newlines, with the
   * Gladstone-Dale coefficient K in m^3/kg ("-" keeps the table's) and the
   * molar mass W in kg/mol (needed by IDEAL_GAS for species not in the table),
   * e.g. "AsH3 2.9e-4 77.95e-3; GaMe3 3.9e-4 114.8e-3". NAME matches the mass
   * fraction arrays as the table does (AsH3 matches Y_AsH3). Default empty.
   */
  void SetSpeciesCoefficients(const char* text);
  const char* GetSpeciesCoefficients() const;
  ///@}

  ///@{
  /**
   * Uniform grids: upsample n by this integer factor (1 to 8) per axis with
   * cosine series (DCT, FFTW) before splining it, for smoother images of
   * coarse data. Costs factor^3 the memory. Default 1 (off). Curvilinear
   * grids ignore it, with a warning.
   */
  void SetUpsampling(int value);
  int GetUpsampling() const;
  ///@}

  ///@{
  /**
   * Unstructured and composite inputs: the spacing of the lattice their field
   * is reconstructed on, dataset units (>= 0). Default 0: the data's own cell
   * size (the median over cells of its size across its thin directions).
   */
  void SetReconstructionSpacing(double value);
  double GetReconstructionSpacing() const;
  ///@}

  ///@{
  /**
   * Unstructured and composite inputs: which regions inside the data's
   * bounds that no cell fills stop light. SOLID_AUTOMATIC (default): gaps the
   * mesh surrounds (touching no side of the bounds but the two the light
   * crosses) and gaps whose outline along the view is convex (a step, a
   * wedge); SOLID_ALL_GAPS: every gap; SOLID_NONE: none (gas, continued
   * smoothly from the flow).
   */
  enum { SOLID_AUTOMATIC = 0, SOLID_ALL_GAPS = 1, SOLID_NONE = 2 };
  void SetSolidBodies(int value);
  int GetSolidBodies() const;
  ///@}

  ///@{
  /**
   * Unstructured and composite inputs: the levels their field is
   * reconstructed on (0 .. 8). Default 0: automatic, nested levels of
   * refinement (ratio 2, up to 8) that follow the mesh's spacing where its
   * cells' sizes differ a lot (the 5th percentile below 0.4 times the median:
   * a mesh graded toward a wall) and ReconstructionSpacing is 0, one lattice
   * otherwise; 1: one lattice; 2 .. 8: levels, at most that many. Inputs
   * with solid bodies keep one lattice. The film's field data
   * "ReconstructionLevels" says which was taken.
   */
  void SetReconstructionLevels(int value);
  int GetReconstructionLevels() const;
  ///@}

  ///@{
  /**
   * Unstructured and composite inputs: the polynomial degree of the moving
   * least squares that fits the samples on the lattice. 2 (the default):
   * quadratics. 3: cubics too, where enough samples reach, over twice the
   * samples: on scattered samples (a jittered tetrahedral mesh, a graded
   * one) 2 to 4 times less error in the film, at about 3 times the fit's
   * cost. Out of 2 .. 3 is an error.
   */
  void SetReconstructionDegree(int value);
  int GetReconstructionDegree() const;
  ///@}

  ///@{
  /**
   * Mass-fraction arrays, by name, with the same association as the density.
   * Each name must resolve to a known species. None (the default): one
   * Gladstone-Dale coefficient for the whole mixture.
   */
  void AddMassFractionArray(const char* name);
  void ClearMassFractionArrays();
  int GetNumberOfMassFractionArrays() const;
  const char* GetMassFractionArray(int index) const;
  ///@}

  ///@{
  /**
   * Gladstone-Dale coefficient K in m^3/kg, used when no mass fractions are
   * given. 0 (the default): standard dry air at Wavelength.
   */
  void SetGladstoneDaleCoefficient(double value);
  double GetGladstoneDaleCoefficient() const;
  ///@}

  ///@{
  /**
   * Vacuum wavelength of the light in metres, 0.2e-6 to 2e-6. Default 532e-9.
   */
  void SetWavelength(double value);
  double GetWavelength() const;
  ///@}

  ///@{
  /**
   * Imaging mode: SHADOWGRAPH, the light where it lands, SCHLIEREN (the
   * default), the light that passes the cutoff of a schlieren bench,
   * INTERFEROMETRY, a Mach-Zehnder interferogram at Wavelength, or
   * BACKGROUND_ORIENTED_SCHLIEREN, a background seen through the volume.
   */
  void SetMode(int value);
  int GetMode() const;
  void SetModeToShadowgraph() { this->SetMode(SHADOWGRAPH); }
  void SetModeToSchlieren() { this->SetMode(SCHLIEREN); }
  void SetModeToInterferometry() { this->SetMode(INTERFEROMETRY); }
  void SetModeToBackgroundOrientedSchlieren() { this->SetMode(BACKGROUND_ORIENTED_SCHLIEREN); }
  ///@}

  ///@{
  /**
   * BACKGROUND_ORIENTED_SCHLIEREN: the background's distance in metres before
   * the volume's mid-plane, on the side the light comes from (more than half
   * the volume's depth). Default 0.5. The film's Irradiance is the
   * background seen through the volume by a telecentric camera focused on it,
   * ReferenceIrradiance the same without the volume; a uniform deflection eps
   * shifts it by BackgroundDistance x eps.
   */
  void SetBackgroundDistance(double value);
  double GetBackgroundDistance() const;
  ///@}

  ///@{
  /**
   * The random-dot background: square dots of side DotSize in metres (0, the
   * default: 3 pixels) on a lattice from the film's corner, each cell dark
   * with probability DotDensity (default 0.5), drawn from (PatternSeed, cell)
   * alone, so the same for any thread count.
   */
  void SetDotSize(double value);
  double GetDotSize() const;
  void SetDotDensity(double value);
  double GetDotDensity() const;
  void SetPatternSeed(int value);
  int GetPatternSeed() const;
  ///@}

  ///@{
  /**
   * A greyscale PNG file as the background instead of the dots (empty, the
   * default: the dots), stretched over the film and mirrored beyond it;
   * colour images are taken by their luminance.
   */
  void SetBackgroundImage(const char* fileName);
  const char* GetBackgroundImage() const;
  ///@}

  ///@{
  /**
   * INTERFEROMETRY: the reference wave's tilt towards +u and +v in radians,
   * each within +-0.1; the fringes are spaced Wavelength / |tilt|. 0 0 (the
   * default): the infinite fringe.
   */
  SCHLIEREN_DECLARE_VECTOR2(ReferenceTilt, double, tu, tv, tilt);
  ///@}

  ///@{
  /**
   * Numerics preset: DRAFT, STANDARD (the default), REFERENCE, or CUSTOM for
   * the numerics as set (starting from STANDARD's).
   */
  void SetAccuracy(int value);
  int GetAccuracy() const;
  void SetAccuracyToDraft() { this->SetAccuracy(DRAFT); }
  void SetAccuracyToStandard() { this->SetAccuracy(STANDARD); }
  void SetAccuracyToReference() { this->SetAccuracy(REFERENCE); }
  void SetAccuracyToCustom() { this->SetAccuracy(CUSTOM); }
  ///@}

  ///@{
  /**
   * Direction the light travels in, one of PLUS_X ... MINUS_Z. Default PLUS_Z.
   */
  void SetViewAxis(int value);
  int GetViewAxis() const;
  void SetViewAxisToPlusX() { this->SetViewAxis(PLUS_X); }
  void SetViewAxisToMinusX() { this->SetViewAxis(MINUS_X); }
  void SetViewAxisToPlusY() { this->SetViewAxis(PLUS_Y); }
  void SetViewAxisToMinusY() { this->SetViewAxis(MINUS_Y); }
  void SetViewAxisToPlusZ() { this->SetViewAxis(PLUS_Z); }
  void SetViewAxisToMinusZ() { this->SetViewAxis(MINUS_Z); }
  ///@}

  ///@{
  /**
   * Pixels of the film image along its u and v axes, 1 .. 65536 each. A side
   * of 0 follows from the other for square pixels over the image window;
   * 0 x 0 (the default) gives the window's long side 512 pixels.
   */
  SCHLIEREN_DECLARE_VECTOR2(ImageResolution, int, width, height, resolution);
  ///@}

  ///@{
  /**
   * Distance in metres from the volume's mid-plane to the plane the camera is
   * focused on, along the light (negative: before the mid-plane). 0 (the
   * default) is a focused image, with no shadow effect for a thin object; in
   * SCHLIEREN mode, the camera focused on the test section's mid-plane.
   */
  void SetScreenDistance(double value);
  double GetScreenDistance() const;
  ///@}

  ///@{
  /**
   * Metres per dataset unit (1e-3 for a dataset in millimetres). Default 1.
   */
  void SetLengthScale(double value);
  double GetLengthScale() const;
  ///@}

  ///@{
  /**
   * The film's rectangle (u0, v0, u1, v1) on the focus plane, in dataset
   * units along the image axes u and v: a zoom at full resolution. All 0 (the
   * default): the volume's bounds projected along the view. Light is launched
   * wherever it can land in the window (the window grown by the largest
   * displacement the volume can cause, within its projection), so a window
   * reproduces the corresponding pixels of the full film.
   */
  SCHLIEREN_DECLARE_VECTOR4(ImageWindow, double, u0, v0, u1, v1, window);
  ///@}

  ///@{
  /**
   * Where the outputs lie: FOCUS_PLANE (the default; on the focus plane and
   * the entry face, in the volume's frame) or XY_PLANE (image u along x, v
   * along y, at z = 0, whatever the view axis: one flat image, as the PNG and
   * TIFF writers want it).
   */
  void SetFilmPlane(int value);
  int GetFilmPlane() const;
  void SetFilmPlaneToFocusPlane() { this->SetFilmPlane(FOCUS_PLANE); }
  void SetFilmPlaneToXYPlane() { this->SetFilmPlane(XY_PLANE); }
  ///@}

  ///@{
  /**
   * IRRADIANCE (the default) or CAMERA: the film then also carries "Counts"
   * (unsigned char for 8 bits, unsigned short above; the active scalars), what
   * a camera records: electrons e = BackgroundLevel x FullWellCapacity x I,
   * with ShotNoise drawn from Poisson(e), plus Gaussian ReadNoise; signal s =
   * clamp(e / FullWellCapacity, 0, 1); counts = round((2^BitDepth - 1) s^Gamma).
   * The noise depends on NoiseSeed and the pixel only.
   */
  void SetSensor(int value);
  int GetSensor() const;
  void SetSensorToIrradiance() { this->SetSensor(IRRADIANCE); }
  void SetSensorToCamera() { this->SetSensor(CAMERA); }
  ///@}

  ///@{
  /**
   * Camera: bits per count, 8, 10, 12 (the default), 14 or 16.
   */
  void SetBitDepth(int value);
  int GetBitDepth() const;
  ///@}

  ///@{
  /**
   * Camera: electrons at full scale, > 0 and <= 1e9. Default 20000.
   */
  void SetFullWellCapacity(double value);
  double GetFullWellCapacity() const;
  ///@}

  ///@{
  /**
   * Camera: the share of full scale that undisturbed light (irradiance 1)
   * reaches, > 0 and <= 1. Default 0.5.
   */
  void SetBackgroundLevel(double value);
  double GetBackgroundLevel() const;
  ///@}

  ///@{
  /**
   * Camera: exponent of the count law, > 0. Default 1 (linear).
   */
  void SetGamma(double value);
  double GetGamma() const;
  ///@}

  ///@{
  /**
   * Camera: Gaussian read noise in electrons RMS, >= 0. Default 0.
   */
  void SetReadNoise(double value);
  double GetReadNoise() const;
  ///@}

  ///@{
  /**
   * Camera: Poisson shot noise on the electrons. Default on.
   */
  void SetShotNoise(bool value);
  bool GetShotNoise() const;
  void ShotNoiseOn() { this->SetShotNoise(true); }
  void ShotNoiseOff() { this->SetShotNoise(false); }
  ///@}

  ///@{
  /**
   * Camera: the noise's seed; the same seed gives the same counts, for any
   * thread count. Default 0.
   */
  void SetNoiseSeed(int value);
  int GetNoiseSeed() const;
  ///@}

  ///@{
  /**
   * Camera: the light-sensitive share of each pixel's area, > 0 and <= 1: a
   * centred square, over which the irradiance is box-integrated (the
   * Irradiance array too). Default 1.
   */
  void SetFillFactor(double value);
  double GetFillFactor() const;
  ///@}

  ///@{
  /**
   * Beam-mesh vertices per pixel edge, 1 to 64. Default 2. CUSTOM accuracy only.
   */
  void SetBeamSubdivision(int value);
  int GetBeamSubdivision() const;
  ///@}

  ///@{
  /**
   * UNIFORM_BEAMS or ADAPTIVE_BEAMS (the default, as STANDARD): bisect the
   * beams whose estimated irradiance error exceeds RefinementTolerance (default
   * 0.03), round after round, up to MaxRefinementLevels (default 1). CUSTOM
   * accuracy only (the presets set their own).
   */
  void SetBeamRefinement(int value);
  int GetBeamRefinement() const;
  void SetBeamRefinementToUniform() { this->SetBeamRefinement(UNIFORM_BEAMS); }
  void SetBeamRefinementToAdaptive() { this->SetBeamRefinement(ADAPTIVE_BEAMS); }
  ///@}

  ///@{
  /**
   * Adaptive refinement: the largest estimated irradiance error a beam may
   * leave, in units of the undisturbed background; finite and > 0. Default 0.03.
   */
  void SetRefinementTolerance(double value);
  double GetRefinementTolerance() const;
  ///@}

  ///@{
  /**
   * Adaptive refinement: how often a beam's edges may be halved, 0 to 12.
   * Default 1.
   */
  void SetMaxRefinementLevels(int value);
  int GetMaxRefinementLevels() const;
  ///@}

  ///@{
  /**
   * The most ray steps one render may plan, all passes and source directions
   * together, 1e3 to 1e15; a render that needs more is refused before it
   * starts, naming what to lower. Default 1e10, about 25 minutes of one core
   * (0.15 us a step). Any preset.
   */
  void SetStepBudget(double value);
  double GetStepBudget() const;
  ///@}

  ///@{
  /**
   * Ray step in cells (multiples of the smallest grid spacing), 1e-3 to 10:
   * fixed, or with a StepTolerance the first step (and the largest where
   * LongestStep is 0 or the medium has no step bounds). Default 1, as
   * the STANDARD preset. CUSTOM accuracy only.
   */
  void SetStepSize(double value);
  double GetStepSize() const;
  ///@}

  ///@{
  /**
   * The direction error in radians allowed over a path as long as the
   * volume's diagonal, 0 to 0.01: steps adapt to the field, StepSize the
   * first, LongestStep the largest. 0: fixed steps (BFEC
   * needs them). Default 1e-7, as the STANDARD preset. CUSTOM accuracy only.
   */
  void SetStepTolerance(double value);
  double GetStepTolerance() const;
  ///@}

  ///@{
  /**
   * With a StepTolerance, the longest step in cells where the spline
   * medium's bricks allow it (each 8-cell brick bounds its steps by the
   * field's fifth differences); StepSize stays the first step and the one
   * every brick allows. 0, or StepSize to 8; 0: StepSize caps every step.
   * Default 1, as the STANDARD preset (DRAFT's is 8). CUSTOM accuracy only.
   */
  void SetLongestStep(double value);
  double GetLongestStep() const;
  ///@}

  ///@{
  /**
   * Ray equation integrated with RK4: TAYLOR_RK4 (unit direction, the default)
   * or EULER_RK4 (optical vector). CUSTOM accuracy only: the presets use
   * TAYLOR_RK4.
   */
  void SetIntegrator(int value);
  int GetIntegrator() const;
  void SetIntegratorToTaylorRK4() { this->SetIntegrator(TAYLOR_RK4); }
  void SetIntegratorToEulerRK4() { this->SetIntegrator(EULER_RK4); }
  ///@}

  ///@{
  /**
   * Backward-forward error compensation around the integrator. Default off.
   * CUSTOM accuracy only.
   */
  void SetBFEC(bool value);
  bool GetBFEC() const;
  void BFECOn() { this->SetBFEC(true); }
  void BFECOff() { this->SetBFEC(false); }
  ///@}

  ///@{
  /**
   * Pixel sampling of the beams: BOX (exact overlap area, the default) or
   * IMPULSE (pixel centres).
   */
  void SetSampling(int value);
  int GetSampling() const;
  void SetSamplingToBox() { this->SetSampling(BOX); }
  void SetSamplingToImpulse() { this->SetSampling(IMPULSE); }
  ///@}

  ///@{
  /**
   * How grad n is reconstructed on uniform grids: SPLINE_DERIVATIVE (the
   * default; the derivative of n's spline, a quarter of the memory),
   * FINITE_DIFFERENCE (4th-order central differences, splined) or SPECTRAL
   * (cosine-series derivatives, splined; most accurate on smooth fields,
   * rings at fronts a few cells wide). Curvilinear grids use the spline
   * derivative whatever this says, with a warning.
   */
  void SetGradient(int value);
  int GetGradient() const;
  void SetGradientToSplineDerivative() { this->SetGradient(SPLINE_DERIVATIVE); }
  void SetGradientToFiniteDifference() { this->SetGradient(FINITE_DIFFERENCE); }
  void SetGradientToSpectral() { this->SetGradient(SPECTRAL); }
  ///@}

  ///@{
  /**
   * Focal length f2 of the schlieren head in metres (the ideal lens's; a thick
   * lens with radii 0 is made to have it). Default 1.
   */
  void SetFocalLength(double value);
  double GetFocalLength() const;
  ///@}

  ///@{
  /**
   * What sits in the schlieren head's focal plane: NO_CUTOFF, KNIFE_EDGE (the
   * default), CIRCULAR_STOP, ANNULAR_STOP, GRADED_FILTER or COLOUR_WHEEL.
   */
  void SetCutoffShape(int value);
  int GetCutoffShape() const;
  void SetCutoffShapeToNone() { this->SetCutoffShape(NO_CUTOFF); }
  void SetCutoffShapeToKnifeEdge() { this->SetCutoffShape(KNIFE_EDGE); }
  void SetCutoffShapeToCircularStop() { this->SetCutoffShape(CIRCULAR_STOP); }
  void SetCutoffShapeToAnnularStop() { this->SetCutoffShape(ANNULAR_STOP); }
  void SetCutoffShapeToGradedFilter() { this->SetCutoffShape(GRADED_FILTER); }
  void SetCutoffShapeToColourWheel() { this->SetCutoffShape(COLOUR_WHEEL); }
  ///@}

  ///@{
  /**
   * Width in metres of the graded filter's linear ramp on the focal plane,
   * across the knife edge's direction and centred on the undisturbed source
   * image (transmission 0.5 there). Default 2e-3.
   */
  void SetGradedWidth(double value);
  double GetGradedWidth() const;
  ///@}

  ///@{
  /**
   * Radius in metres on the focal plane at which the colour wheel reaches
   * full saturation; its hue is the direction of the source image's shift
   * from +u towards +v, red at 0 degrees. Default 1e-3.
   */
  void SetColourWheelRadius(double value);
  double GetColourWheelRadius() const;
  ///@}

  ///@{
  /**
   * Knife edge direction, degrees from the image u axis. 0 (the default): the
   * edge runs along u and blocks from -v, so the image shows deflection along v
   * (light deflected towards +v brightens). 90: the edge runs along v and
   * blocks from +u (light deflected towards -u brightens).
   */
  void SetKnifeEdgeAngle(double value);
  double GetKnifeEdgeAngle() const;
  ///@}

  ///@{
  /**
   * Fraction of the undisturbed source image the knife edge covers, 0 to 1.
   * Default 0.5. Not clamped: a value outside 0 .. 1 is reported as an error.
   */
  void SetCutoff(double value);
  double GetCutoff() const;
  ///@}

  ///@{
  /**
   * Stop diameters in metres on the focal plane: the circular stop's
   * (StopDiameter), the annular stop's outer (StopDiameter) and inner
   * (StopInnerDiameter) ones. Defaults 2e-3 and 1.5e-3.
   */
  void SetStopDiameter(double value);
  double GetStopDiameter() const;
  void SetStopInnerDiameter(double value);
  double GetStopInnerDiameter() const;
  ///@}

  ///@{
  /**
   * The light source, as imaged on the focal plane: SLIT (the default; its
   * length 10 x SourceSize, along the knife edge) or CIRCLE.
   */
  void SetSourceShape(int value);
  int GetSourceShape() const;
  void SetSourceShapeToSlit() { this->SetSourceShape(SLIT); }
  void SetSourceShapeToCircle() { this->SetSourceShape(CIRCLE); }
  ///@}

  ///@{
  /**
   * Size of the source image on the focal plane in metres: the slit's height
   * (across the knife edge) or the circle's diameter. Default 1e-3.
   */
  void SetSourceSize(double value);
  double GetSourceSize() const;
  ///@}

  ///@{
  /**
   * How the extended source is modelled: ANALYTIC (the default) or SAMPLED.
   */
  void SetSourceModel(int value);
  int GetSourceModel() const;
  void SetSourceModelToAnalytic() { this->SetSourceModel(ANALYTIC); }
  void SetSourceModelToSampled() { this->SetSourceModel(SAMPLED); }
  ///@}

  ///@{
  /**
   * How the SAMPLED source's directions leave the medium: TRACED (the
   * default), each traced; or PERTURBED, predicted from 5 traces (the centre
   * and the extreme tilts along u and v) quadratically in each tilt, checked
   * against one more traced direction (field data SourcePerturbationError).
   */
  void SetSourceDirections(int value);
  int GetSourceDirections() const;
  void SetSourceDirectionsToTraced() { this->SetSourceDirections(TRACED); }
  void SetSourceDirectionsToPerturbed() { this->SetSourceDirections(PERTURBED); }
  ///@}

  ///@{
  /**
   * Directions traced for the SAMPLED source, 1 to 100000. Default 256.
   * CUSTOM accuracy only.
   */
  void SetSourceSamples(int value);
  int GetSourceSamples() const;
  ///@}

  ///@{
  /**
   * The schlieren head: IDEAL_LENS (the default) or THICK_LENS.
   */
  void SetLensModel(int value);
  int GetLensModel() const;
  void SetLensModelToIdeal() { this->SetLensModel(IDEAL_LENS); }
  void SetLensModelToThick() { this->SetLensModel(THICK_LENS); }
  ///@}

  ///@{
  /**
   * Distance in metres from the volume's mid-plane to the lens (its first
   * vertex), beyond half the volume's depth. 0 (the default): 1 m, or 1.05
   * times the half depth of a volume deeper than 1.9 m.
   */
  void SetLensDistance(double value);
  double GetLensDistance() const;
  ///@}

  ///@{
  /**
   * Thick lens: signed radii of its two surfaces in metres (positive: centre
   * of curvature further along the light). 0 (the default): that surface of
   * a symmetric biconvex lens of focal length FocalLength, +-2 (GlassIndex - 1)
   * FocalLength.
   */
  void SetLensRadius1(double value);
  double GetLensRadius1() const;
  void SetLensRadius2(double value);
  double GetLensRadius2() const;
  ///@}

  ///@{
  /**
   * Thick lens: centre thickness in metres (default 0.01) and refractive
   * index of the glass (default 1.5).
   */
  void SetLensThickness(double value);
  double GetLensThickness() const;
  void SetGlassIndex(double value);
  double GetGlassIndex() const;
  ///@}

  ///@{
  /**
   * Clear diameter of the lens in metres, centred on the image window's
   * centre; light outside it is lost. 0 (the default): unlimited.
   */
  void SetLensAperture(double value);
  double GetLensAperture() const;
  ///@}

protected:
  vtkSchlierenImageFilter();
  ~vtkSchlierenImageFilter() override;

  // The settings' time, and later than a render whose film was sized before
  // its input was read: the next update then sizes it for square pixels.
  vtkMTimeType GetMTime() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
                         vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
                          vtkInformationVector* outputVector) override;
  // Marks the source-plane map (output 1) not generated when nothing asks for
  // it: then the render skips it, and a later request for it runs again.
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputVector,
                             vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
                  vtkInformationVector* outputVector) override;

private:
  vtkSchlierenImageFilter(const vtkSchlierenImageFilter&) = delete;
  void operator=(const vtkSchlierenImageFilter&) = delete;

  struct Arrays;
  // RequestData's array lookups: a problem naming the array, or nothing.
  void SelectArrays(vtkDataSet* input, Arrays& arrays); // throws
  // One structured grid (image, rectilinear, curvilinear) on this process:
  // its arrays selected and rendered. Throws on bad input.
  void RenderGrid(const schlieren::Scene& scene, vtkDataSet* input, vtkImageData* film,
                  vtkImageData* map);
  std::string SelectDensity(vtkDataSet* input, Arrays& arrays, int& association);
  std::string SelectPressureAndTemperature(vtkDataSet* input, Arrays& arrays, int& association);

  // After an error (reported, outputs empty): RequestData's 1, with
  // GetErrorCode() set, and the settings and input it was for.
  int Refused();
  vtkMTimeType RunKey();
  vtkMTimeType RefusedFor = 0;

  // RequestData's route over several ranks (SchlierenRenderPieces.h): true
  // when rendered, false after an error.
  // An unstructured or composite input split over the ranks: its samples
  // gathered on rank 0, which renders (SchlierenRenderPieces.h).
  bool RequestScatteredPieces(vtkDataObject* input, const schlieren::Scene& scene,
                              vtkInformationVector* outputVector, vtkImageData* film,
                              vtkImageData* map);
  // An image or rectilinear grid, each rank holding its piece (scene: the
  // one a render on one rank takes, for a grid found stretched).
  bool RequestPieces(vtkInformation* inInfo, vtkDataSet* input, const schlieren::Scene& scene,
                     const schlierenvtk::Pieces& pieces, vtkInformationVector* outputVector,
                     vtkImageData* film, vtkImageData* map);
  // Collective: a grid found stretched on the pieces (axes: its whole axes),
  // each rank's piece read again with a curvilinear piece's ghosts and
  // traced over the ranks, or where not (`reason`) read again whole and
  // rendered on rank 0 alone. arrays: those of this rank's first piece.
  void RenderStretched(const schlieren::Scene& scene, vtkRectilinearGrid* axes,
                       const schlierenvtk::Pieces& pieces, const Arrays& arrays, vtkImageData* film,
                       vtkImageData* map);
  // Collective: a structured grid, each rank's piece (read with a curvilinear
  // piece's ghosts) traced over the ranks, or where not read again whole and
  // rendered on rank 0 alone. problem: this rank's error so far.
  void RenderCurvilinear(const schlieren::Scene& scene, vtkStructuredGrid* piece,
                         const schlierenvtk::Pieces& pieces, const Arrays& arrays,
                         const std::string& problem, vtkImageData* film, vtkImageData* map);
  void RenderWholeOnRankZero(const schlieren::Scene& scene, const schlierenvtk::Pieces& pieces,
                             const std::string& reason, vtkImageData* film, vtkImageData* map);

  // Every setting lives in the core's description of the scene (its defaults
  // included); the setters write straight into it.
  struct Internals;
  std::unique_ptr<Internals> Internal;
  std::vector<std::string> MassFractionArrays;
};

#undef SCHLIEREN_DECLARE_VECTOR4
#undef SCHLIEREN_DECLARE_VECTOR2
#undef SCHLIEREN_DECLARE_VECTOR

#endif
