<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <!-- The labels are the Python names (spaces removed): keep them stable. -->
    <SourceProxy class="vtkSchlierenImageFilter"
                 label="Schlieren Image"
                 name="SchlierenImage">
      <Documentation long_help="Shadowgraph image of a density field, as an optical bench records it."
                     short_help="Shadowgraph image of a refractive flow.">
        Traces collimated light through the refractive-index field of an image
        dataset (Gladstone-Dale, from a density array and optional species mass
        fractions) and senses it on a film plane. Output 0 is the film image,
        point array Irradiance (1 = undisturbed light), in dataset coordinates on
        the focus plane; output 1 is the source-plane map, Deflection (rad, 2
        components along the image axes) and OpticalPathDifference (m). Image
        axes (u, v): (y, z) for a +-X view, (z, x) for +-Y, (x, y) for +-Z,
        whatever the sign of the view direction.
      </Documentation>
      <InputProperty command="SetInputConnection"
                     name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="any"
                          name="input_array"
                          number_of_components="1" />
        <Documentation>An image dataset (uniform grid) with a density array as
        point or cell data.</Documentation>
      </InputProperty>

      <StringVectorProperty command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2"
                            label="Density"
                            name="Density"
                            number_of_elements="5">
        <ArrayListDomain attribute_type="Scalars"
                         input_domain_name="input_array"
                         name="array_list">
          <RequiredProperties>
            <Property function="Input"
                      name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>Density in kg/m^3: a 1-component point or cell array of
        any numeric type. Values must be finite and non-negative.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty clean_command="ClearMassFractionArrays"
                            command="AddMassFractionArray"
                            label="Mass Fractions"
                            name="MassFractions"
                            number_of_elements_per_command="1"
                            repeat_command="1">
        <ArrayListDomain attribute_type="Scalars"
                         input_domain_name="input_array"
                         name="array_list">
          <RequiredProperties>
            <Property function="Input"
                      name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Hints>
          <!-- Empty by default: the domain would pick the first array. -->
          <NoDefault />
        </Hints>
        <Documentation>Optional species mass-fraction arrays, with the same
        association as the density. Each name must name a known species, bare
        or as a CFD array name (CH4, Y_CH4, Y(CH4), MassFraction_CH4); then
        n = 1 + rho sum_k Y_k K_k(wavelength). Empty: one coefficient for the
        whole gas (Gladstone Dale Coefficient).</Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty command="SetGladstoneDaleCoefficient"
                            default_values="0"
                            label="Gladstone Dale Coefficient"
                            name="GladstoneDaleCoefficient"
                            number_of_elements="1">
        <DoubleRangeDomain min="0"
                           name="range" />
        <Documentation>Gladstone-Dale coefficient K in m^3/kg, n = 1 + K rho,
        used when no mass fractions are given. 0 (the default) means standard
        dry air at the wavelength (about 2.26e-4 m^3/kg at 532 nm).</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty command="SetWavelength"
                            default_values="532e-9"
                            label="Wavelength"
                            name="Wavelength"
                            number_of_elements="1">
        <DoubleRangeDomain max="2e-6"
                           min="2e-7"
                           name="range" />
        <Documentation>Vacuum wavelength of the light in metres (0.2e-6 to
        2e-6). Default 532e-9.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty command="SetMode"
                         default_values="0"
                         label="Mode"
                         name="Mode"
                         number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Shadowgraph"
                 value="0" />
        </EnumerationDomain>
        <Documentation>Imaging mode. Shadowgraph: the film records where the
        light lands, focused ScreenDistance from the volume's mid-plane.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty command="SetViewAxis"
                         default_values="4"
                         label="View Axis"
                         name="ViewAxis"
                         number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="+X"
                 value="0" />
          <Entry text="-X"
                 value="1" />
          <Entry text="+Y"
                 value="2" />
          <Entry text="-Y"
                 value="3" />
          <Entry text="+Z"
                 value="4" />
          <Entry text="-Z"
                 value="5" />
        </EnumerationDomain>
        <Documentation>Direction the light travels in. The image axes (u, v)
        are (y, z) for +-X, (z, x) for +-Y and (x, y) for +-Z, in world
        coordinates: a -axis view is the mirror image of what a camera looking
        along the light sees.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty command="SetImageResolution"
                         default_values="512 512"
                         label="Image Resolution"
                         name="ImageResolution"
                         number_of_elements="2">
        <IntRangeDomain max="65536 65536"
                        min="1 1"
                        name="range" />
        <Documentation>Pixels of the film image along u and v. The image window
        is the volume's bounds projected along the view.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty command="SetScreenDistance"
                            default_values="0"
                            label="Screen Distance"
                            name="ScreenDistance"
                            number_of_elements="1">
        <Documentation>Distance in metres from the volume's mid-plane to the
        plane the camera is focused on, along the light (negative: before the
        mid-plane). 0 is a focused image, with no shadow effect for a thin
        object.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty command="SetLengthScale"
                            default_values="1"
                            label="Length Scale"
                            name="LengthScale"
                            number_of_elements="1">
        <DoubleRangeDomain min="1e-300"
                           name="range" />
        <Documentation>Metres per dataset unit (0.001 for a dataset in
        millimetres). The outputs stay in dataset units.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty command="SetBeamSubdivision"
                         default_values="2"
                         label="Beam Subdivision"
                         name="BeamSubdivision"
                         number_of_elements="1"
                         panel_visibility="advanced">
        <IntRangeDomain max="64"
                        min="1"
                        name="range" />
        <Documentation>Beam-mesh vertices per pixel edge: more resolves
        strongly curved ray maps better, at quadratic cost.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty command="SetStepSize"
                            default_values="0.5"
                            label="Step Size"
                            name="StepSize"
                            number_of_elements="1"
                            panel_visibility="advanced">
        <DoubleRangeDomain max="10"
                           min="0.001"
                           name="range" />
        <Documentation>Ray integration step in cells (multiples of the
        smallest grid spacing).</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty command="SetIntegrator"
                         default_values="0"
                         label="Integrator"
                         name="Integrator"
                         number_of_elements="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry text="Taylor RK4"
                 value="0" />
          <Entry text="Euler RK4"
                 value="1" />
        </EnumerationDomain>
        <Documentation>Ray equation integrated with RK4: Taylor RK4, the
        unit-direction system (the default), or Euler RK4, the classic
        optical-vector system.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty command="SetBFEC"
                         default_values="0"
                         label="BFEC"
                         name="BFEC"
                         number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Backward-forward error compensation around the
        integrator.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty command="SetSampling"
                         default_values="0"
                         label="Sampling"
                         name="Sampling"
                         number_of_elements="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry text="Box"
                 value="0" />
          <Entry text="Impulse"
                 value="1" />
        </EnumerationDomain>
        <Documentation>How beams deposit light on pixels: Box, the exact
        overlap area (the default), or Impulse, pixel centres only (for
        comparison).</Documentation>
      </IntVectorProperty>

      <IntVectorProperty command="SetGradient"
                         default_values="0"
                         label="Gradient"
                         name="Gradient"
                         number_of_elements="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry text="Spline Derivative"
                 value="0" />
          <Entry text="Grid Gradient"
                 value="1" />
        </EnumerationDomain>
        <Documentation>How grad n is reconstructed: Spline Derivative, the
        derivative of the cubic spline of n (the default, a quarter of the
        memory), or Grid Gradient, splined 4th-order central differences.</Documentation>
      </IntVectorProperty>

      <Hints>
        <RepresentationType port="0" type="Slice" view="RenderView" />
        <RepresentationType port="1" type="Slice" view="RenderView" />
        <ShowInMenu category="Schlieren" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
