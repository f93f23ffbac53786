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
  xtas/cmd_task.cpp
  xtas/cmd_mistakes.cpp
  xtas/cmd_anticipate.cpp
  xtas/cmd_live.cpp
  xtas/cmd_import.cpp
  xtas/cmd_exchange.cpp
  xtas/cmd_agree.cpp
)
target_link_libraries(xtas PRIVATE xtas_ml xtas_synth)
target_compile_definitions(xtas PRIVATE XTAS_VERSION="${PROJECT_VERSION}")
target_compile_options(xtas PRIVATE ${XTAS_WARNING_FLAGS})

add_executable(xtas-workbench workbench/main.cpp)
target_link_libraries(xtas-workbench PRIVATE xtas_ui)
target_compile_definitions(xtas-workbench PRIVATE XTAS_VERSION="${PROJECT_VERSION}" XTAS_SAMPLE_DIR="${XTAS_SAMPLE_DIR}")
target_compile_options(xtas-workbench PRIVATE ${XTAS_WARNING_FLAGS})

# Fixed paths, not GNUInstallDirs: workbench/main.cpp finds the sample at <bindir>/../share/xtas/samples.
install(TARGETS xtas xtas-workbench RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/samples/toycar DESTINATION share/xtas/samples)

# The workbench's translations: translations/*.ts compiled to .qm and embedded under :/i18n.
# `cmake --build build/release --target update_translations` refreshes the .ts from the sources.
file(GLOB XTAS_TR_SOURCES ${CMAKE_SOURCE_DIR}/ui/*.cpp ${CMAKE_SOURCE_DIR}/ui/*.h
     ${CMAKE_SOURCE_DIR}/core/annotation/*.cpp ${CMAKE_SOURCE_DIR}/core/jobs/*.cpp ${CMAKE_SOURCE_DIR}/core/session/*.cpp ${CMAKE_SOURCE_DIR}/app/workbench/*.cpp)
set(XTAS_TS_FILES ${CMAKE_SOURCE_DIR}/translations/xtas_de.ts ${CMAKE_SOURCE_DIR}/translations/xtas_zh_CN.ts)
qt_add_lupdate(xtas-workbench TS_FILES ${XTAS_TS_FILES} SOURCES ${XTAS_TR_SOURCES}
               INCLUDE_DIRECTORIES ${CMAKE_SOURCE_DIR}/core ${CMAKE_SOURCE_DIR}/ui OPTIONS -no-obsolete -locations none)
qt_add_lrelease(xtas-workbench TS_FILES ${XTAS_TS_FILES} QM_FILES_OUTPUT_VARIABLE XTAS_QM_FILES)
qt_add_resources(xtas-workbench xtas_translations PREFIX /i18n BASE ${CMAKE_CURRENT_BINARY_DIR} FILES ${XTAS_QM_FILES})
set(XTAS_QM_FILES ${XTAS_QM_FILES} PARENT_SCOPE)
# The program reads the embedded copies (:/i18n); the files are installed too so the package ships them visibly.
install(FILES ${XTAS_QM_FILES} DESTINATION share/xtas/translations)
