# libFuzzer targets (Debian's clang; preset "fuzz"; scripts/fuzz.sh runs them). xtas_core is built
# with -fsanitize=fuzzer-no-link,address,undefined by the top level when XTAS_FUZZ is on.
set(XTAS_FUZZ_TARGETS npy_header npy_matrix label_file mapping dataset_json model_json annotation_json
    review_json suggestions_json vlm_answer eaf track_tables)
foreach(target IN LISTS XTAS_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.cpp fuzzinput.h)
  target_link_libraries(fuzz_${target} PRIVATE xtas_core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${target} PRIVATE ${XTAS_WARNING_FLAGS})
  list(APPEND XTAS_FUZZ_BINARIES fuzz_${target})
endforeach()
# model.json is read by xtas_ml, which needs torch; its reader is plain C++ and compiled in here.
target_sources(fuzz_model_json PRIVATE ${CMAKE_SOURCE_DIR}/core/ml/modelbundle.cpp ${CMAKE_SOURCE_DIR}/core/ml/modelconfig.cpp)
add_custom_target(fuzz_all DEPENDS ${XTAS_FUZZ_BINARIES})
