# The documentation against the sources: the user guide's property tables
# against the plugin's XML, and every link and numerics citation.
# Standard-library Python only (Debian's python3); nothing to build.
find_program(SCHLIEREN_PYTHON3 python3)
if(NOT SCHLIEREN_PYTHON3)
  message(FATAL_ERROR "python3 is needed for the documentation tests (Debian: python3).")
endif()

set(docs_checks "${CMAKE_CURRENT_SOURCE_DIR}")
set(plugin_xml "${PROJECT_SOURCE_DIR}/Plugin/SchlierenImage.xml.in")

add_test(NAME Docs.PropertyTables
  COMMAND "${SCHLIEREN_PYTHON3}" "${docs_checks}/check_property_tables.py"
          "${plugin_xml}" "${PROJECT_SOURCE_DIR}/docs")
# The check itself: each kind of drift, made on a copy of the tables, is reported.
add_test(NAME Docs.PropertyTablesDetectDrift
  COMMAND "${SCHLIEREN_PYTHON3}" "${docs_checks}/check_property_tables.py"
          "${plugin_xml}" "${PROJECT_SOURCE_DIR}/docs" --self-test)
add_test(NAME Docs.Links
  COMMAND "${SCHLIEREN_PYTHON3}" "${docs_checks}/check_links.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(Docs.PropertyTables Docs.PropertyTablesDetectDrift Docs.Links
  PROPERTIES LABELS Docs)
