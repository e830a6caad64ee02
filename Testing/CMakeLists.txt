add_subdirectory(Core)
add_subdirectory(Docs)

# No Core stage includes a stage above it (scripts/check_layers.py gives the order).
find_program(SCHLIEREN_PYTHON3 python3)
if(NOT SCHLIEREN_PYTHON3)
  message(FATAL_ERROR "Core.Layers needs python3 (Debian: python3)")
endif()
add_test(NAME Core.Layers
  COMMAND ${SCHLIEREN_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
          ${PROJECT_SOURCE_DIR}/Core)
if(SCHLIEREN_BUILD_PARAVIEW)
  add_subdirectory(Filters)
  add_subdirectory(Python)
  add_subdirectory(Install)
endif()
