# One QtTest executable per class; ctest runs them all headless.
# Tests that read ../shared (real GTEA files) skip with a message when it is absent.
get_filename_component(XTAS_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)

function(xtas_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} testutil.h)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Qt6::Test)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${XTAS_WARNING_FLAGS})
  target_compile_definitions(${name} PRIVATE
    XTAS_SHARED_DIR="${XTAS_SHARED_DIR}"
    XTAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XTAS_BIN="$<TARGET_FILE:xtas>")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600)
endfunction()

xtas_add_test(test_segments SOURCES test_segments.cpp LIBS xtas_core)
xtas_add_test(test_vocabulary SOURCES test_vocabulary.cpp LIBS xtas_core)
xtas_add_test(test_labelfile SOURCES test_labelfile.cpp LIBS xtas_core)
xtas_add_test(test_npy SOURCES test_npy.cpp LIBS xtas_core)
xtas_add_test(test_dataset SOURCES test_dataset.cpp LIBS xtas_core)
xtas_add_test(test_annotationdocument SOURCES test_annotationdocument.cpp LIBS xtas_core)
xtas_add_test(test_validator SOURCES test_validator.cpp LIBS xtas_core)
xtas_add_test(test_synth SOURCES test_synth.cpp LIBS xtas_core)
xtas_add_test(test_scenerenderer SOURCES test_scenerenderer.cpp LIBS xtas_core ${OpenCV_LIBS})
target_include_directories(test_scenerenderer PRIVATE ${OpenCV_INCLUDE_DIRS})
xtas_add_test(test_videoframereader SOURCES test_videoframereader.cpp LIBS xtas_core)
xtas_add_test(test_metrics SOURCES test_metrics.cpp LIBS xtas_core)
xtas_add_test(test_ml SOURCES test_ml.cpp LIBS xtas_ml)
xtas_add_test(test_uncertainty SOURCES test_uncertainty.cpp LIBS xtas_core)
xtas_add_test(test_vlm SOURCES test_vlm.cpp LIBS xtas_core)
xtas_add_test(test_vlmclient SOURCES test_vlmclient.cpp LIBS xtas_core Qt6::Network)
xtas_add_test(test_cli SOURCES test_cli.cpp LIBS xtas_core)
add_dependencies(test_cli xtas)
xtas_add_test(test_cli_engine SOURCES test_cli_engine.cpp LIBS xtas_core)
add_dependencies(test_cli_engine xtas)
xtas_add_test(test_mainwindow SOURCES test_mainwindow.cpp LIBS xtas_ui)
