# The two programs. Thin: parse arguments, build objects, start.
add_executable(xtas
  xtas/main.cpp
  xtas/cliutil.h xtas/cliutil.cpp
  xtas/commands.h
  xtas/cmd_validate.cpp
  xtas/cmd_synth.cpp
  xtas/cmd_score.cpp
  xtas/cmd_train.cpp
  xtas/cmd_predict.cpp
  xtas/cmd_experiment.cpp
  xtas/cmd_conformal.cpp
  xtas/cmd_calibrate.cpp
  xtas/cmd_vlm.cpp
  xtas/cmd_extract.cpp
)
target_link_libraries(xtas PRIVATE xtas_ml)
target_compile_definitions(xtas PRIVATE XTAS_VERSION="${PROJECT_VERSION}")
target_compile_options(xtas PRIVATE ${XTAS_WARNING_FLAGS})

add_executable(xtas-workbench workbench/main.cpp)
target_link_libraries(xtas-workbench PRIVATE xtas_ui)
target_compile_definitions(xtas-workbench PRIVATE XTAS_VERSION="${PROJECT_VERSION}" XTAS_SAMPLE_DIR="${XTAS_SAMPLE_DIR}")
target_compile_options(xtas-workbench PRIVATE ${XTAS_WARNING_FLAGS})

install(TARGETS xtas xtas-workbench RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/samples/toycar DESTINATION share/xtas/samples)
