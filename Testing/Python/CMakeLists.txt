# pvpython and pvbatch tests of the ParaView plugin, loaded by path.
find_program(SCHLIEREN_PVPYTHON pvpython HINTS "${ParaView_PREFIX_PATH}/bin")
find_program(SCHLIEREN_PVBATCH pvbatch HINTS "${ParaView_PREFIX_PATH}/bin")
# The MPI that ParaView is built with (Open MPI on Debian).
find_program(SCHLIEREN_MPIEXEC NAMES mpiexec.openmpi mpiexec)
if(NOT SCHLIEREN_PVPYTHON OR NOT SCHLIEREN_PVBATCH OR NOT SCHLIEREN_MPIEXEC)
  message(FATAL_ERROR "pvpython, pvbatch and mpiexec are needed for the plugin tests "
    "(Debian: paraview python3-paraview openmpi-bin); found '${SCHLIEREN_PVPYTHON}', "
    "'${SCHLIEREN_PVBATCH}', '${SCHLIEREN_MPIEXEC}'.")
endif()

set(plugin "$<TARGET_FILE:Schlieren>")
set(script_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(work_dir "${CMAKE_CURRENT_BINARY_DIR}/Parallel")

add_test(NAME Python.SchlierenImage
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestSchlierenImage.py" "${plugin}")

# One rank writes the volume and the reference image; two ranks must match it.
add_test(NAME Python.ParallelReference
  COMMAND "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering
          "${script_dir}/TestSchlierenParallel.py" "${plugin}" "${work_dir}" write)
# --allow-run-as-root and --oversubscribe are Open MPI's: containers run tests
# as root, and machines may have fewer cores than ranks.
add_test(NAME Python.Parallel2Ranks
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering
          "${script_dir}/TestSchlierenParallel.py" "${plugin}" "${work_dir}" compare)

# A test script run twice over: `write` on one rank (its 1-rank films, in
# `dir`), then `compare` on 2, 3 and 4 ranks, which must give those films:
# tests Python.<name>Reference and Python.<name><N>Ranks.
function(schlieren_rank_tests name script dir)
  string(TOLOWER "schlieren_${name}" fixture)
  add_test(NAME Python.${name}Reference
    COMMAND "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering "${script}" "${plugin}" "${dir}" write)
  set_tests_properties(Python.${name}Reference PROPERTIES TIMEOUT 300 LABELS Python
    FIXTURES_SETUP ${fixture})
  foreach(ranks 2 3 4)
    add_test(NAME Python.${name}${ranks}Ranks
      COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n ${ranks}
              "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering
              "${script}" "${plugin}" "${dir}" compare)
    set_tests_properties(Python.${name}${ranks}Ranks PROPERTIES TIMEOUT 300 LABELS Python
      FIXTURES_REQUIRED ${fixture})
  endforeach()
endfunction()

# Distributed tracing: partitioned volumes and 1-rank films written first, then
# 2, 3 and 4 ranks (each tracing its own piece) must give the same films.
set(distributed_dir "${CMAKE_CURRENT_BINARY_DIR}/Distributed")
schlieren_rank_tests(Distributed "${script_dir}/TestSchlierenDistributed.py" "${distributed_dir}")

# Curvilinear grids of cell data and left-handed ones, each rank tracing its
# own piece: the 1-rank films first, then 2, 3 and 4 ranks must give them.
schlieren_rank_tests(CurvilinearOnRanks "${script_dir}/TestCurvilinearOnRanks.py"
                     "${CMAKE_CURRENT_BINARY_DIR}/CurvilinearOnRanks")

# Unstructured and composite inputs split over ranks (RedistributeDataSet, a
# one-piece file, a decomposed OpenFOAM case): the 1-rank films first, then
# 2, 3 and 4 ranks must give them to the bit.
schlieren_rank_tests(Scattered "${script_dir}/TestScatteredOnRanks.py"
                     "${CMAKE_CURRENT_BINARY_DIR}/ScatteredOnRanks")

# Resample To Image on 2 ranks serves its own split: every rank stops, naming why.
add_test(NAME Python.ResampleOnRanks
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering
          "${script_dir}/TestResampleOnRanks.py" "${plugin}")
set_tests_properties(Python.ResampleOnRanks PROPERTIES TIMEOUT 300 LABELS Python)

# The client-server way: pvpython starts pvserver on 2 ranks and renders there.
find_program(SCHLIEREN_PVSERVER pvserver HINTS "${ParaView_PREFIX_PATH}/bin")
if(SCHLIEREN_PVSERVER)
  add_test(NAME Python.DistributedServer
    COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
            "${script_dir}/TestSchlierenServer.py" "${plugin}" "${distributed_dir}"
            "${SCHLIEREN_MPIEXEC}" "${SCHLIEREN_PVSERVER}")
  set_tests_properties(Python.DistributedServer PROPERTIES TIMEOUT 300 LABELS Python
    FIXTURES_REQUIRED schlieren_distributed)
endif()

# First sight: an error then its fix renders again; arrays found by name.
add_test(NAME Python.FirstSight
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestFirstSight.py" "${plugin}" "${PROJECT_SOURCE_DIR}/Data/demo_volume.vti")
set_tests_properties(Python.FirstSight PROPERTIES TIMEOUT 300 LABELS Python)

# ParaView's tutorial dataset through the Exodus reader and Resample To Image
# (Data/disk_out_ref.ex2; its provenance is in Data/README.md).
add_test(NAME Python.DiskOutRef
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestDiskOutRef.py" "${plugin}"
          "${PROJECT_SOURCE_DIR}/Data/disk_out_ref.ex2")

# Composite input as one scene: halves of the demo volume as a multiblock.
add_test(NAME Python.Composite
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestComposite.py" "${plugin}" "${PROJECT_SOURCE_DIR}/Data/demo_volume.vti")

# A polyhedral mesh refined as snappyHexMesh refines: the cubic fit errs as
# its samples' image does and draws no line at the refinement.
add_test(NAME Python.PolyhedralRefinement
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestPolyhedralRefinement.py" "${plugin}")

# vtkOverlappingAMR through the levels route (and the composite route with
# ReconstructionSpacing set): ParaView's AMR pulse source
# and 2-level hierarchies (the finest data wins; a level with no grid).
add_test(NAME Python.AMR
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestAMR.py" "${plugin}")

# vtkOverlappingAMR whose blocks are spread over ranks (a .vth of the AMR
# pulse, its reader handing each rank its blocks): the levels route on 2, 3
# and 4 ranks gives the 1-rank film to the bit.
schlieren_rank_tests(AMR "${script_dir}/TestAMROnRanks.py" "${CMAKE_CURRENT_BINARY_DIR}/AMROnRanks")

# Real solver output (rhoCentralFoam tutorials) straight from the OpenFOAM reader.
add_test(NAME Python.OpenFOAM
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestOpenFOAM.py" "${plugin}" "${PROJECT_SOURCE_DIR}/Data/openfoam")

# Each solver family's reader (OpenFOAM, Fluent, SU2's Tecplot and .vtm, PLOT3D, CGNS,
# AMReX) on a tiny sample written by solver_samples.py, as docs/guide/input-*.md open it.
add_test(NAME Python.SolverReaders
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestSolverReaders.py" "${plugin}" "${CMAKE_CURRENT_BINARY_DIR}/SolverReaders")

set_tests_properties(Python.SchlierenImage Python.ParallelReference Python.Parallel2Ranks
  Python.DiskOutRef Python.OpenFOAM Python.Composite Python.PolyhedralRefinement Python.AMR
  Python.SolverReaders
  PROPERTIES TIMEOUT 300 LABELS Python)
set_tests_properties(Python.ParallelReference PROPERTIES FIXTURES_SETUP schlieren_parallel)
set_tests_properties(Python.Parallel2Ranks PROPERTIES FIXTURES_REQUIRED schlieren_parallel)

# scripts/render_time_series.py on a 3-step series: generated first, rendered
# on 1 rank and on 2 (one step per rank at a time, --symmetric), then compared.
set(series_dir "${CMAKE_CURRENT_BINARY_DIR}/TimeSeries")
set(series_script "${PROJECT_SOURCE_DIR}/scripts/render_time_series.py")
set(series_files "${series_dir}/series_0000.vti" "${series_dir}/series_0001.vti"
                 "${series_dir}/series_0002.vti")
# The resolution TestTimeSeries.py expects (WIDTH).
set(series_options --plugin "${plugin}" --density rho --resolution 128 128 --mode Shadowgraph
                   --screen-distance 1)
add_test(NAME Python.TimeSeriesGenerate
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestTimeSeries.py" "${plugin}" "${series_dir}" generate)
add_test(NAME Python.TimeSeries1Rank
  COMMAND "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering "${series_script}"
          ${series_options} --output-dir "${series_dir}/1rank" ${series_files})
add_test(NAME Python.TimeSeries2Ranks
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --symmetric --force-offscreen-rendering "${series_script}"
          ${series_options} --output-dir "${series_dir}/2ranks" ${series_files})
# The camera's counts, 16-bit frames, on 2 ranks (each step its own seed).
add_test(NAME Python.TimeSeriesCamera
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --symmetric --force-offscreen-rendering "${series_script}"
          ${series_options} --sensor Camera --read-noise 3 --noise-seed 5
          --output-dir "${series_dir}/camera" ${series_files})
# Without --symmetric only rank 0 would run the script: it must say so and stop.
add_test(NAME Python.TimeSeriesNeedsSymmetric
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering "${series_script}"
          ${series_options} --output-dir "${series_dir}/not-symmetric" ${series_files})
add_test(NAME Python.TimeSeriesCompare
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering
          "${script_dir}/TestTimeSeries.py" "${plugin}" "${series_dir}" compare)

set_tests_properties(Python.TimeSeriesGenerate Python.TimeSeries1Rank Python.TimeSeries2Ranks
                     Python.TimeSeriesCamera Python.TimeSeriesNeedsSymmetric
                     Python.TimeSeriesCompare
  PROPERTIES TIMEOUT 300 LABELS Python)
set_tests_properties(Python.TimeSeriesGenerate PROPERTIES FIXTURES_SETUP schlieren_series)
set_tests_properties(Python.TimeSeries1Rank Python.TimeSeries2Ranks Python.TimeSeriesCamera
  PROPERTIES
  FIXTURES_REQUIRED schlieren_series FIXTURES_SETUP schlieren_series_frames)
set_tests_properties(Python.TimeSeriesNeedsSymmetric PROPERTIES
  FIXTURES_REQUIRED schlieren_series PASS_REGULAR_EXPRESSION "add --symmetric")
set_tests_properties(Python.TimeSeriesCompare PROPERTIES
  FIXTURES_REQUIRED "schlieren_series;schlieren_series_frames")

# scripts/render_image_set.py over TestTimeSeries.py's series: 12 images (2 snapshots x 3
# knife-edge angles x 2 drawn noise seeds) on 1 rank and on 2, byte for byte the same;
# resumed after a kill; rendered again from the stored properties; bad plans refused.
set(image_set_dir "${CMAKE_CURRENT_BINARY_DIR}/ImageSet")
set(image_set_test "${script_dir}/TestImageSet.py" "${plugin}" "${series_dir}" "${image_set_dir}")
set(image_set_run "${PROJECT_SOURCE_DIR}/scripts/render_image_set.py" --plugin "${plugin}"
                  --plan "${image_set_dir}/plan.json" ${series_files})
add_test(NAME Python.ImageSetPlan
  COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering ${image_set_test} plans)
add_test(NAME Python.ImageSet1Rank
  COMMAND "${SCHLIEREN_PVBATCH}" --force-offscreen-rendering ${image_set_run}
          --output "${image_set_dir}/1rank")
add_test(NAME Python.ImageSet2Ranks
  COMMAND "${SCHLIEREN_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
          "${SCHLIEREN_PVBATCH}" --symmetric --force-offscreen-rendering ${image_set_run}
          --output "${image_set_dir}/2ranks")
foreach(pair Resume:resume Compare:compare BadPlans:bad-plans Examples:examples
             OpenFOAM:openfoam RankFails:rank-fails)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 step)
  list(GET pair 1 word)
  add_test(NAME Python.ImageSet${step}
    COMMAND "${SCHLIEREN_PVPYTHON}" --force-offscreen-rendering ${image_set_test} ${word})
endforeach()
set_tests_properties(Python.ImageSetPlan Python.ImageSet1Rank Python.ImageSet2Ranks
                     Python.ImageSetResume Python.ImageSetCompare Python.ImageSetBadPlans
                     Python.ImageSetExamples Python.ImageSetOpenFOAM Python.ImageSetRankFails
  PROPERTIES TIMEOUT 300 LABELS Python)
set_tests_properties(Python.ImageSetPlan PROPERTIES
  FIXTURES_REQUIRED schlieren_series FIXTURES_SETUP schlieren_image_set_plan)
set_tests_properties(Python.ImageSet1Rank Python.ImageSet2Ranks PROPERTIES
  FIXTURES_REQUIRED "schlieren_series;schlieren_image_set_plan"
  FIXTURES_SETUP schlieren_image_sets)
set_tests_properties(Python.ImageSetResume Python.ImageSetCompare Python.ImageSetExamples
  PROPERTIES FIXTURES_REQUIRED "schlieren_series;schlieren_image_set_plan;schlieren_image_sets")
set_tests_properties(Python.ImageSetBadPlans Python.ImageSetOpenFOAM Python.ImageSetRankFails
  PROPERTIES
  FIXTURES_REQUIRED "schlieren_series;schlieren_image_set_plan")

# The film on screen, headless: Show and SaveScreenshot in the film view and in
# a 3D view, under a display of its own (scripts/headless.sh: Xvfb).
add_test(NAME Python.FilmScreenshot
  COMMAND "${PROJECT_SOURCE_DIR}/scripts/headless.sh" "${SCHLIEREN_PVBATCH}"
          "${script_dir}/TestFilmScreenshot.py" "${plugin}" "${PROJECT_SOURCE_DIR}/Data/demo_volume.vti"
          "${CMAKE_CURRENT_BINARY_DIR}/FilmScreenshot")
set_tests_properties(Python.FilmScreenshot PROPERTIES TIMEOUT 300 LABELS Python)
