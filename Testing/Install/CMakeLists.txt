# The installed tree, used as its users would use it. Fixtures: the build
# installed into an emptied prefix (cmake --install), then a separate CMake
# project configured against it alone (External/, CMAKE_PREFIX_PATH) and built
# once; pvpython with the installed plugin and Python module; and the Debian
# packages made by cpack, unpacked into an empty root (test_debian_package.sh).
set(prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")
set(external "${CMAKE_CURRENT_BINARY_DIR}/External")
set(volume "${PROJECT_SOURCE_DIR}/Data/demo_volume.vti")
set(plugins_xml "${prefix}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/Schlieren.plugins.xml")
set(python_dir "${prefix}/${SCHLIEREN_PYTHON_DESTINATION}")

add_test(NAME Install.Prefix
  COMMAND "${CMAKE_COMMAND}" -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/InstallPrefix.cmake")
set_tests_properties(Install.Prefix PROPERTIES FIXTURES_SETUP schlieren_installed)

add_test(NAME Install.CxxConfigure
  COMMAND "${CMAKE_COMMAND}" -S "${CMAKE_CURRENT_SOURCE_DIR}/External" -B "${external}"
          -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
          -DSCHLIEREN_SOURCE_DIR=${PROJECT_SOURCE_DIR})
add_test(NAME Install.CxxBuild COMMAND "${CMAKE_COMMAND}" --build "${external}" --parallel 2)
set_tests_properties(Install.CxxConfigure PROPERTIES
  FIXTURES_REQUIRED schlieren_installed FIXTURES_SETUP schlieren_external_configured)
set_tests_properties(Install.CxxBuild PROPERTIES PROCESSORS 2
  FIXTURES_REQUIRED schlieren_external_configured FIXTURES_SETUP schlieren_external_built)

add_test(NAME Install.CxxThinLens COMMAND "${external}/TestInstalledThinLens")
add_test(NAME Install.CxxCoreOnly COMMAND "${external}/TestInstalledCore")
add_test(NAME Install.CxxExample
  COMMAND "${external}/examples/schlieren_render_vti" "${volume}"
          "${CMAKE_CURRENT_BINARY_DIR}/example_shadowgraph.png")
set_tests_properties(Install.CxxThinLens Install.CxxCoreOnly Install.CxxExample PROPERTIES
  FIXTURES_REQUIRED schlieren_external_built)
set_tests_properties(Install.CxxExample PROPERTIES PASS_REGULAR_EXPRESSION "256 x 256 pixels")

# By name: the installed plugin list, named by PV_PLUGIN_CONFIG_FILE as for any
# prefix but /usr (where paraview.conf names it: Package.DebInstallRoot).
set(pvpython_env "PV_PLUGIN_CONFIG_FILE=${plugins_xml}")
add_test(NAME Install.PythonLoadByName
  COMMAND "${CMAKE_COMMAND}" -E env --unset=PV_PLUGIN_PATH ${pvpython_env}
          "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${CMAKE_CURRENT_SOURCE_DIR}/TestInstalledPython.py" by-name
          "${prefix}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/Schlieren" "${volume}")
set_tests_properties(Install.PythonLoadByName PROPERTIES FIXTURES_REQUIRED schlieren_installed)
# The Python module: against the proxy, and the example script.
if(SCHLIEREN_WRAP_PYTHON)
  add_test(NAME Install.PythonWrappedMatchesProxy
    COMMAND "${CMAKE_COMMAND}" -E env --unset=PV_PLUGIN_PATH ${pvpython_env} PYTHONPATH=${python_dir}
            "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/TestInstalledPython.py" wrapped "${python_dir}" "${volume}"
            "${PROJECT_SOURCE_DIR}/Examples")
  add_test(NAME Install.PythonExample
    COMMAND "${CMAKE_COMMAND}" -E env PYTHONPATH=${python_dir}
            "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
            "${PROJECT_SOURCE_DIR}/Examples/render_shadowgraph.py" --input "${volume}"
            --output "${CMAKE_CURRENT_BINARY_DIR}/example_shadowgraph_python.png")
  set_tests_properties(Install.PythonWrappedMatchesProxy Install.PythonExample PROPERTIES
    FIXTURES_REQUIRED schlieren_installed)
  set_tests_properties(Install.PythonExample PROPERTIES PASS_REGULAR_EXPRESSION "256 x 256 pixels")
endif()

# The Debian packages, from this build (compiled for this machine unless
# SCHLIEREN_NATIVE=OFF: packaged anyway here, for their layout only).
set(package_dir "${CMAKE_CURRENT_BINARY_DIR}/package")
set(allow_native)
if(SCHLIEREN_NATIVE)
  set(allow_native -DALLOW_NATIVE=ON)
  add_test(NAME Package.NativeRefused
    COMMAND "${CMAKE_COMMAND}" -DCPACK=${CMAKE_CPACK_COMMAND}
            -DCONFIG=${PROJECT_BINARY_DIR}/CPackConfig.cmake
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/package-refused -DEXPECT=refused
            -P "${CMAKE_CURRENT_SOURCE_DIR}/RunCPack.cmake")
endif()
add_test(NAME Package.Deb
  COMMAND "${CMAKE_COMMAND}" -DCPACK=${CMAKE_CPACK_COMMAND}
          -DCONFIG=${PROJECT_BINARY_DIR}/CPackConfig.cmake -DOUT=${package_dir} -DEXPECT=made
          ${allow_native} -P "${CMAKE_CURRENT_SOURCE_DIR}/RunCPack.cmake")
set_tests_properties(Package.Deb PROPERTIES FIXTURES_SETUP schlieren_deb)
add_test(NAME Package.DebInstallRoot
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_debian_package.sh" "${package_dir}"
          "${CMAKE_CURRENT_BINARY_DIR}/deb-root" "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}"
          "${CMAKE_COMMAND}" "${CMAKE_INSTALL_LIBDIR}" "${SCHLIEREN_WRAP_PYTHON}")
set_tests_properties(Package.DebInstallRoot PROPERTIES FIXTURES_REQUIRED schlieren_deb)

get_property(schlieren_install_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${schlieren_install_tests} PROPERTIES TIMEOUT 600 LABELS Install)
