/**
 * @class   vtkSchlierenImageFilter
 * @brief   shadowgraph image of a refractive flow, as an optical bench records it
 *
 * vtkSchlierenImageFilter takes a vtkImageData holding a density field (point or
 * cell data) and produces the image that collimated light passing through it
 * forms on a film plane. The physics lives in the schlieren core library; this
 * class only translates VTK data and settings to it and back.
 *
 * Refractive index. n = 1 + rho sum_k Y_k K_k(lambda) (Gladstone-Dale), with
 * rho the array selected by SetInputArrayToProcess(0, ...) (1 component, any
 * numeric type; by default the active point scalars) and Y_k the mass-fraction
 * arrays named with AddMassFractionArray() (same association as the density;
 * each name resolves to a species: "Y_CH4", "CH4", "Y(CH4)",
 * "MassFraction_CH4"). Without mass fractions n = 1 + K rho, with
 * K = GladstoneDaleCoefficient, where the default 0 means "the coefficient of
 * standard dry air at Wavelength". Outside the volume the index is uniform: the
 * mean of n over the samples on the volume's six boundary faces.
 *
 * Units. The core works in SI metres. Dataset coordinates are multiplied by
 * LengthScale (metres per dataset unit) on the way in and divided by it on the
 * way out, so the outputs lie in dataset units. ScreenDistance and Wavelength
 * are in metres, GladstoneDaleCoefficient in m^3/kg, density in kg/m^3.
 * StepSize is in cells: the ray step is StepSize * (smallest spacing) *
 * LengthScale metres.
 *
 * Output 0, the film-plane image: point array "Irradiance" (float, 1 where the
 * light is undisturbed). The image lies in world (dataset) coordinates, one
 * layer thick, on the focus plane: ScreenDistance (along the light) from the
 * volume's mid-plane. Pixel (i, j) images the focus-plane point at
 * u = origin_u + i spacing_u, v = origin_v + j spacing_v, where the image axes
 * (u, v) do not depend on the sign of the view direction:
 *
 *   view  +-X: u = y, v = z, extent [0,0] x [0,w-1] x [0,h-1]
 *   view  +-Y: u = z, v = x, extent [0,h-1] x [0,0] x [0,w-1]
 *   view  +-Z: u = x, v = y, extent [0,w-1] x [0,h-1] x [0,0]
 *
 * (w, h) = ImageResolution. A -axis view is thus the mirror image of what a
 * camera looking along the light would see. The image window is the volume's
 * bounds projected along the view, split into w x h pixels whose centres are
 * the image points.
 *
 * Output 1, the source-plane map, on the same pixel grid in the plane where the
 * light enters the volume: "Deflection" (2 components, rad: towards +u and +v)
 * and "OpticalPathDifference" (m, against undisturbed light), one pixel-centre
 * ray each.
 *
 * Errors (missing or multi-component arrays, unknown species, non-finite or
 * negative density, non-positive index, more memory than the machine has) are
 * reported with vtkErrorMacro and leave both outputs empty. The input is never
 * modified. In a parallel pipeline the filter asks for the whole input on every
 * piece and renders on piece 0 only; the other pieces are empty.
 *
 * @sa vtkImageSlab vtkResampleToImage
 */

#ifndef vtkSchlierenImageFilter_h
#define vtkSchlierenImageFilter_h

#include "SchlierenFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

#include <string> // For the mass-fraction array names
#include <vector> // For the mass-fraction array names

class vtkDataArray;
class vtkImageData;

class SCHLIERENFILTERS_EXPORT vtkSchlierenImageFilter : public vtkImageAlgorithm {
public:
  static vtkSchlierenImageFilter* New();
  // No ';' after the macro: it ends with an access specifier, and an empty
  // declaration there trips -Wpedantic.
  // clang-format off
  vtkTypeMacro(vtkSchlierenImageFilter, vtkImageAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;
  // clang-format on

  enum Modes { SHADOWGRAPH = 0 };

  enum ViewAxes { PLUS_X = 0, MINUS_X, PLUS_Y, MINUS_Y, PLUS_Z, MINUS_Z };

  enum Integrators {
    TAYLOR_RK4 = 0, ///< RK4 on the unit-direction system (the default)
    EULER_RK4       ///< RK4 on the classic optical-vector system
  };

  enum SamplingModes {
    BOX = 0, ///< exact pixel/triangle overlap area
    IMPULSE  ///< pixel centres only, for comparison
  };

  enum GradientMethods {
    SPLINE_DERIVATIVE = 0, ///< derivative of the spline of n
    GRID_GRADIENT          ///< splined 4th-order central differences
  };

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
  vtkSetClampMacro(GladstoneDaleCoefficient, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(GladstoneDaleCoefficient, double);
  ///@}

  ///@{
  /**
   * Vacuum wavelength of the light in metres, 0.2e-6 to 2e-6. Default 532e-9.
   */
  vtkSetClampMacro(Wavelength, double, 0.2e-6, 2.0e-6);
  vtkGetMacro(Wavelength, double);
  ///@}

  ///@{
  /**
   * Imaging mode. Only SHADOWGRAPH exists so far.
   */
  vtkSetClampMacro(Mode, int, SHADOWGRAPH, SHADOWGRAPH);
  vtkGetMacro(Mode, int);
  void SetModeToShadowgraph() { this->SetMode(SHADOWGRAPH); }
  ///@}

  ///@{
  /**
   * Direction the light travels in, one of PLUS_X ... MINUS_Z. Default PLUS_Z.
   */
  vtkSetClampMacro(ViewAxis, int, PLUS_X, MINUS_Z);
  vtkGetMacro(ViewAxis, int);
  void SetViewAxisToPlusX() { this->SetViewAxis(PLUS_X); }
  void SetViewAxisToMinusX() { this->SetViewAxis(MINUS_X); }
  void SetViewAxisToPlusY() { this->SetViewAxis(PLUS_Y); }
  void SetViewAxisToMinusY() { this->SetViewAxis(MINUS_Y); }
  void SetViewAxisToPlusZ() { this->SetViewAxis(PLUS_Z); }
  void SetViewAxisToMinusZ() { this->SetViewAxis(MINUS_Z); }
  ///@}

  ///@{
  /**
   * Pixels of the film image along its u and v axes. Default 512 x 512.
   */
  vtkSetVector2Macro(ImageResolution, int);
  vtkGetVector2Macro(ImageResolution, int);
  ///@}

  ///@{
  /**
   * Distance in metres from the volume's mid-plane to the plane the camera is
   * focused on, along the light (negative: before the mid-plane). 0 (the
   * default) is a focused image, with no shadow effect for a thin object.
   */
  vtkSetMacro(ScreenDistance, double);
  vtkGetMacro(ScreenDistance, double);
  ///@}

  ///@{
  /**
   * Metres per dataset unit (1e-3 for a dataset in millimetres). Default 1.
   */
  vtkSetClampMacro(LengthScale, double, 1e-300, VTK_DOUBLE_MAX);
  vtkGetMacro(LengthScale, double);
  ///@}

  ///@{
  /**
   * Beam-mesh vertices per pixel edge, 1 to 64. Default 2.
   */
  vtkSetClampMacro(BeamSubdivision, int, 1, 64);
  vtkGetMacro(BeamSubdivision, int);
  ///@}

  ///@{
  /**
   * Ray step in cells (multiples of the smallest grid spacing), 1e-3 to 10.
   * Default 0.5.
   */
  vtkSetClampMacro(StepSize, double, 1e-3, 10.0);
  vtkGetMacro(StepSize, double);
  ///@}

  ///@{
  /**
   * Ray equation integrated with RK4: TAYLOR_RK4 (unit direction, the default)
   * or EULER_RK4 (optical vector).
   */
  vtkSetClampMacro(Integrator, int, TAYLOR_RK4, EULER_RK4);
  vtkGetMacro(Integrator, int);
  void SetIntegratorToTaylorRK4() { this->SetIntegrator(TAYLOR_RK4); }
  void SetIntegratorToEulerRK4() { this->SetIntegrator(EULER_RK4); }
  ///@}

  ///@{
  /**
   * Backward-forward error compensation around the integrator. Default off.
   */
  vtkSetMacro(BFEC, bool);
  vtkGetMacro(BFEC, bool);
  vtkBooleanMacro(BFEC, bool);
  ///@}

  ///@{
  /**
   * Pixel sampling of the beams: BOX (exact overlap area, the default) or
   * IMPULSE (pixel centres).
   */
  vtkSetClampMacro(Sampling, int, BOX, IMPULSE);
  vtkGetMacro(Sampling, int);
  void SetSamplingToBox() { this->SetSampling(BOX); }
  void SetSamplingToImpulse() { this->SetSampling(IMPULSE); }
  ///@}

  ///@{
  /**
   * How grad n is reconstructed: SPLINE_DERIVATIVE (the default, a quarter of
   * the memory) or GRID_GRADIENT.
   */
  vtkSetClampMacro(Gradient, int, SPLINE_DERIVATIVE, GRID_GRADIENT);
  vtkGetMacro(Gradient, int);
  void SetGradientToSplineDerivative() { this->SetGradient(SPLINE_DERIVATIVE); }
  void SetGradientToGridGradient() { this->SetGradient(GRID_GRADIENT); }
  ///@}

protected:
  vtkSchlierenImageFilter();
  ~vtkSchlierenImageFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
                         vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
                          vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
                  vtkInformationVector* outputVector) override;

  double GladstoneDaleCoefficient;
  double Wavelength;
  int Mode;
  int ViewAxis;
  int ImageResolution[2];
  double ScreenDistance;
  double LengthScale;
  int BeamSubdivision;
  double StepSize;
  int Integrator;
  bool BFEC;
  int Sampling;
  int Gradient;

private:
  vtkSchlierenImageFilter(const vtkSchlierenImageFilter&) = delete;
  void operator=(const vtkSchlierenImageFilter&) = delete;

  // Builds the medium, renders and fills both outputs; throws on bad input.
  void Render(vtkImageData* input, vtkDataArray* density, const std::string& densityName,
              int association, const std::vector<vtkDataArray*>& fractions, vtkImageData* film,
              vtkImageData* map);

  std::vector<std::string> MassFractionArrays;
};

#endif
