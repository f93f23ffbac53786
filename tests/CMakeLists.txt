# One QtTest executable per class; ctest runs them all headless.
# Tests that read ../shared (real GTEA files) skip with a message when it is absent.
get_filename_component(XTAS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)

function(xtas_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} testutil.h scriptedserver.h)
  # Many tests generate their data with the synthetic generator.
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} xtas_synth Qt6::Test)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${XTAS_WARNING_FLAGS})
  target_compile_definitions(${name} PRIVATE
    XTAS_SHARED_DIR="${XTAS_SHARED_DIR}"
    XTAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XTAS_BIN="$<TARGET_FILE:xtas>")
  add_test(NAME ${name} COMMAND ${name})
  # Hang guards only, never a speed check: QtTest's per-function watchdog (5 minutes by default)
  # killed a training test on a busy 2-core machine, so both limits sit far above any real run.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;QTEST_FUNCTION_TIMEOUT=1500000" TIMEOUT 1800)
endfunction()

# The headless core tests: they link xtas_core only (no torch, no xtas binary), so the sanitizer
# build (preset "asan") builds and runs just these, as one target and the ctest label "core".
set(XTAS_CORE_TESTS
  test_segments test_vocabulary test_labelfile test_npy test_dataset test_annotationdocument
  test_annotationeditor test_validator test_synth test_scenerenderer test_videoframereader
  test_metrics test_intent test_anticipation test_uncertainty test_vlm test_vlmclient test_vlmcorrection
  test_interchange test_agreement test_session test_parallel_plan_runner test_predictionsinfo)

xtas_add_test(test_segments SOURCES test_segments.cpp LIBS xtas_core)
xtas_add_test(test_vocabulary SOURCES test_vocabulary.cpp LIBS xtas_core)
xtas_add_test(test_labelfile SOURCES test_labelfile.cpp LIBS xtas_core)
xtas_add_test(test_npy SOURCES test_npy.cpp LIBS xtas_core)
xtas_add_test(test_dataset SOURCES test_dataset.cpp LIBS xtas_core)
xtas_add_test(test_annotationdocument SOURCES test_annotationdocument.cpp LIBS xtas_core)
xtas_add_test(test_annotationeditor SOURCES test_annotationeditor.cpp LIBS xtas_core)
xtas_add_test(test_session SOURCES test_session.cpp LIBS xtas_core)
xtas_add_test(test_predictionsinfo SOURCES test_predictionsinfo.cpp LIBS xtas_core)
xtas_add_test(test_validator SOURCES test_validator.cpp LIBS xtas_core)
xtas_add_test(test_synth SOURCES test_synth.cpp LIBS xtas_core)
xtas_add_test(test_scenerenderer SOURCES test_scenerenderer.cpp LIBS xtas_core ${OpenCV_LIBS})
target_include_directories(test_scenerenderer PRIVATE ${OpenCV_INCLUDE_DIRS})
xtas_add_test(test_videoframereader SOURCES test_videoframereader.cpp LIBS xtas_core)
xtas_add_test(test_metrics SOURCES test_metrics.cpp LIBS xtas_core)
xtas_add_test(test_ml SOURCES test_ml.cpp LIBS xtas_ml)
xtas_add_test(test_session_inference SOURCES test_session_inference.cpp LIBS xtas_ml)
xtas_add_test(test_intent SOURCES test_intent.cpp LIBS xtas_core)
xtas_add_test(test_anticipation SOURCES test_anticipation.cpp LIBS xtas_core)
xtas_add_test(test_cli_intent SOURCES test_cli_intent.cpp LIBS xtas_core)
add_dependencies(test_cli_intent xtas)
xtas_add_test(test_interchange SOURCES test_interchange.cpp LIBS xtas_core)
xtas_add_test(test_agreement SOURCES test_agreement.cpp LIBS xtas_core)
xtas_add_test(test_cli_exchange SOURCES test_cli_exchange.cpp LIBS xtas_core)
add_dependencies(test_cli_exchange xtas)
xtas_add_test(test_segmentimport SOURCES test_segmentimport.cpp LIBS xtas_core)
add_dependencies(test_segmentimport xtas)
xtas_add_test(test_uncertainty SOURCES test_uncertainty.cpp LIBS xtas_core)
xtas_add_test(test_vlm SOURCES test_vlm.cpp LIBS xtas_core)
xtas_add_test(test_vlmclient SOURCES test_vlmclient.cpp LIBS xtas_core Qt6::Network)
xtas_add_test(test_vlmcorrection SOURCES test_vlmcorrection.cpp LIBS xtas_core Qt6::Network)
xtas_add_test(test_cli SOURCES test_cli.cpp LIBS xtas_core)
add_dependencies(test_cli xtas)
xtas_add_test(test_cli_engine SOURCES test_cli_engine.cpp LIBS xtas_core)
add_dependencies(test_cli_engine xtas)
xtas_add_test(test_reliability SOURCES test_reliability.cpp LIBS xtas_core Qt6::Network)
add_dependencies(test_reliability xtas)
xtas_add_test(test_mainwindow SOURCES test_mainwindow.cpp LIBS xtas_ui)
xtas_add_test(test_featureextraction SOURCES test_featureextraction.cpp LIBS xtas_ml ${OpenCV_LIBS})
target_include_directories(test_featureextraction PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_featureextraction xtas)
xtas_add_test(test_workbench SOURCES test_workbench.cpp LIBS xtas_ui)
target_compile_definitions(test_workbench PRIVATE XTAS_WORKBENCH_BIN="$<TARGET_FILE:xtas-workbench>")
add_dependencies(test_workbench xtas-workbench)
xtas_add_test(test_workbench_exchange SOURCES test_workbench_exchange.cpp LIBS xtas_ui)
xtas_add_test(test_workbench_defects SOURCES test_workbench_defects.cpp LIBS xtas_ui)
target_compile_definitions(test_workbench_defects PRIVATE XTAS_WORKBENCH_BIN="$<TARGET_FILE:xtas-workbench>" XTAS_VERSION_TEXT="${PROJECT_VERSION}")
add_dependencies(test_workbench_defects xtas-workbench)
xtas_add_test(test_workbench_session SOURCES test_workbench_session.cpp LIBS xtas_ui)
target_compile_definitions(test_workbench_session PRIVATE XTAS_WORKBENCH_BIN="$<TARGET_FILE:xtas-workbench>")
add_dependencies(test_workbench_session xtas-workbench)
xtas_add_test(test_jobs SOURCES test_jobs.cpp LIBS xtas_core)
add_dependencies(test_jobs xtas)
xtas_add_test(test_modelloop SOURCES test_modelloop.cpp LIBS xtas_ui)
xtas_add_test(test_liveview SOURCES test_liveview.cpp LIBS xtas_ui)
add_dependencies(test_liveview xtas)
xtas_add_test(test_menu_actions SOURCES test_menu_actions.cpp LIBS xtas_ui)
add_dependencies(test_menu_actions xtas)
add_dependencies(test_modelloop xtas)
# The translations: complete, in step with the sources, compiled (the .qm files come from app/).
xtas_add_test(test_translations SOURCES test_translations.cpp LIBS xtas_ui)
list(GET XTAS_QM_FILES 0 XTAS_FIRST_QM)
get_filename_component(XTAS_QM_DIR "${XTAS_FIRST_QM}" DIRECTORY)
target_compile_definitions(test_translations PRIVATE XTAS_LUPDATE="$<TARGET_FILE:Qt6::lupdate>" XTAS_QM_DIR="${XTAS_QM_DIR}")
add_dependencies(test_translations xtas-workbench)

xtas_add_test(test_parallel_plan_runner SOURCES test_parallel_plan_runner.cpp LIBS xtas_core)
xtas_add_test(test_experiment_plan SOURCES test_experiment_plan.cpp LIBS xtas_ml)
add_dependencies(test_experiment_plan xtas)
xtas_add_test(test_architecture_experiment SOURCES test_architecture_experiment.cpp LIBS xtas_ml)
add_dependencies(test_architecture_experiment xtas)
# A real one-node Slurm cluster (Debian's slurmctld, slurmd, munge) started and stopped by the test;
# skips without root or the packages.
xtas_add_test(test_slurm SOURCES test_slurm.cpp LIBS xtas_core)
add_dependencies(test_slurm xtas)
set_tests_properties(test_slurm PROPERTIES TIMEOUT 900)

set_tests_properties(${XTAS_CORE_TESTS} PROPERTIES LABELS core)
add_custom_target(core_tests DEPENDS ${XTAS_CORE_TESTS})
add_test(NAME test_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${PROJECT_VERSION})
