# xtas_ui: Qt Widgets on top of the core (xtas_core, and xtas_ml's plain-C++ API for inference
# jobs). No ML or file-format work here.
add_library(xtas_ui STATIC
  statusline.h statusline.cpp
  mainwindow.h mainwindow.cpp mainwindow_editing.cpp mainwindow_jobs.cpp mainwindow_review.cpp mainwindow_intent.cpp mainwindow_exchange.cpp mainwindow_session.cpp mainwindow_status.cpp
  nownextpanel.h nownextpanel.cpp
  jobspanel.h jobspanel.cpp
  trainingcurves.h trainingcurves.cpp
  finetunedialog.h finetunedialog.cpp
  settingsdialog.h settingsdialog.cpp
  reviewpanel.h reviewpanel.cpp
  timelinewidget.h timelinewidget.cpp
  videopanel.h videopanel.cpp
  labelpalette.h labelpalette.cpp
  inspectorpanel.h inspectorpanel.cpp
  playbackcontroller.h playbackcontroller.cpp
  datasettreemodel.h datasettreemodel.cpp
  ${CMAKE_SOURCE_DIR}/resources/resources.qrc
)
target_include_directories(xtas_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(xtas_ui PUBLIC xtas_ml Qt6::Widgets)
target_compile_options(xtas_ui PRIVATE ${XTAS_WARNING_FLAGS})
