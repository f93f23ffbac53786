cmake_minimum_required(VERSION 3.25)
project(xtas VERSION 0.1.0 LANGUAGES CXX DESCRIPTION "XTAS Workbench: uncertainty-aware action segmentation")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(XTAS_BUILD_TESTS "Build the test suite" ON)
option(XTAS_BUILD_BENCH "Build the benchmarks" ON)
option(XTAS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(XTAS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(XTAS_FUZZ "Build the libFuzzer targets in fuzz/ (clang; preset fuzz)" OFF)

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Network Test LinguistTools)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# Project-wide rules (docs/architecture.md): torch headers use `slots`, so Qt keywords stay off everywhere.
add_compile_definitions(QT_NO_KEYWORDS QT_NO_URL_CAST_FROM_STRING QT_NO_CAST_TO_ASCII)
set(XTAS_WARNING_FLAGS -Wall -Wextra -Wpedantic)
if(XTAS_WARNINGS_AS_ERRORS)
  list(APPEND XTAS_WARNING_FLAGS -Werror)
endif()

# The sanitizer build (preset "asan") instruments everything it compiles; any UB report fails.
if(XTAS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzz build (preset "fuzz", clang): everything it compiles gets libFuzzer's coverage
# instrumentation and ASan + UBSan; only fuzz/'s targets and what they link are built.
if(XTAS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "XTAS_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the programs find the bundled sample when run from the build tree.
set(XTAS_SAMPLE_DIR "${CMAKE_SOURCE_DIR}/samples/toycar")

add_subdirectory(core)
add_subdirectory(ui)
add_subdirectory(app)

if(XTAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(XTAS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(XTAS_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation and the Debian package (README "Install"): `cmake --install build/release --prefix DIR`
# and `cd build/release && cpack -G DEB` lay out the same tree; app/ installs the programs, the
# sample and the translations, this adds what makes the workbench appear in a desktop's menu.
include(GNUInstallDirs)
install(FILES resources/xtas-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
# The desktop entry's Icon=xtas resolves through the hicolor theme: scalable SVG, PNG at its real size.
install(FILES resources/icons/xtas.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES resources/icons/xtas.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/64x64/apps)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME xtas)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "XTAS maintainers <maintainers@users.noreply.xtasworkbench.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "The xtas command line (train, predict, score, calibrate, conformal\n"
       "prediction, VLM correction, import and export) and the xtas-workbench\n"
       "desktop program for annotating, auditing and correcting action\n"
       "segmentations, with a small sample dataset.")
# The package owns /usr; a plain `cmake --install` keeps CMAKE_INSTALL_PREFIX (/usr/local unless --prefix).
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON) # as dh_strip would: Debian ships programs without their symbol tables
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends from the linked libraries (dpkg-shlibdeps): Qt 6, OpenCV, LibTorch as Debian packages them.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
