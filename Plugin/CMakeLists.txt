# The ParaView plugin: vtkSchlierenImageFilter (the Filters module, built into
# the plugin library) and its server-manager XML. The library lands in
# <build>/lib/paraview-5.11/plugins/Schlieren/Schlieren.so, and installs into
# <prefix>/<libdir>/paraview-5.11/plugins/Schlieren/.

# The panel's visibility conditions, each written once: SchlierenImage.xml.in
# refers to them as @SHOW_IF_<NAME>@, in a property's or a group's <Hints>.
# Values are the filter's enum values (see vtkSchlierenImageFilter.h).
function(schlieren_show_if name property values)
  set(SHOW_IF_${name}
    "<PropertyWidgetDecorator type=\"GenericDecorator\" mode=\"visibility\" property=\"${property}\" values=\"${values}\" />"
    PARENT_SCOPE)
endfunction()
schlieren_show_if(DENSITY_ARRAY DensitySource 0)
schlieren_show_if(IDEAL_GAS DensitySource 1)
schlieren_show_if(SCHLIEREN Mode 1)
schlieren_show_if(INTERFEROMETRY Mode 2)
schlieren_show_if(BOS Mode 3)
schlieren_show_if(CAMERA Sensor 1)
schlieren_show_if(KNIFE_EDGE CutoffShape 1)
schlieren_show_if(EDGE_DIRECTION CutoffShape "1 4") # knife edge or graded filter
schlieren_show_if(GRADED_FILTER CutoffShape 4)
schlieren_show_if(COLOUR_WHEEL CutoffShape 5)
schlieren_show_if(STOP CutoffShape "2 3") # circular or annular
schlieren_show_if(ANNULAR_STOP CutoffShape 3)
schlieren_show_if(SAMPLED_SOURCE SourceModel 1)
schlieren_show_if(THICK_LENS LensModel 1)
schlieren_show_if(CUSTOM_ACCURACY Accuracy 3)
# Refinement's tolerance and depth: Custom numerics with adaptive beams only.
schlieren_show_if(ADAPTIVE_BEAMS BeamRefinement 1)
set(SHOW_IF_CUSTOM_ADAPTIVE_BEAMS
  "<PropertyWidgetDecorator type=\"CompositeDecorator\"><Expression type=\"and\">${SHOW_IF_CUSTOM_ACCURACY}${SHOW_IF_ADAPTIVE_BEAMS}</Expression></PropertyWidgetDecorator>")

# configure_file would turn a misspelt @NAME@ into nothing, and a hint would
# vanish without a word: refuse any name not defined above.
set(schlieren_xml_in "${CMAKE_CURRENT_SOURCE_DIR}/SchlierenImage.xml.in")
file(READ "${schlieren_xml_in}" schlieren_xml_text)
string(REGEX MATCHALL "@[A-Za-z0-9_]+@" schlieren_xml_refs "${schlieren_xml_text}")
list(REMOVE_DUPLICATES schlieren_xml_refs)
foreach(ref IN LISTS schlieren_xml_refs)
  string(REPLACE "@" "" ref "${ref}")
  if(NOT DEFINED ${ref})
    message(FATAL_ERROR "Plugin/SchlierenImage.xml.in uses @${ref}@, which Plugin/CMakeLists.txt "
      "does not define.")
  endif()
endforeach()

set(schlieren_xml "${CMAKE_CURRENT_BINARY_DIR}/SchlierenImage.xml")
configure_file("${schlieren_xml_in}" "${schlieren_xml}" @ONLY)
# For Testing/Filters (TestSchlierenXml), which checks it against the filter.
set_property(GLOBAL PROPERTY SCHLIEREN_PLUGIN_XML "${schlieren_xml}")

# Schlieren::Filters is built and installed by the top-level CMakeLists.txt.
paraview_add_plugin(Schlieren
  VERSION "${PROJECT_VERSION}"
  MODULES Schlieren::Filters
  SERVER_MANAGER_XML "${schlieren_xml}"
  # The film's grey colour map on a client (see the file).
  SOURCES SchlierenFilmLook.cxx)
target_link_libraries(Schlieren PRIVATE
  ParaView::RemotingServerManager ParaView::RemotingViews schlieren_warnings)
