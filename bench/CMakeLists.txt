# Benchmarks. Run them by hand; they are not part of ctest.
# The engine against plain PyTorch (bench/mstcn_pytorch.py on /usr/bin/python3).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE xtas_ml)
target_compile_definitions(bench_engine PRIVATE XTAS_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(bench_engine PRIVATE ${XTAS_WARNING_FLAGS})

# The BiLSTM's fused recurrence against torch's LSTM (training step time).
add_executable(bench_lstm bench_lstm.cpp)
target_link_libraries(bench_lstm PRIVATE xtas_ml)
target_compile_options(bench_lstm PRIVATE ${XTAS_WARNING_FLAGS})

# Feature extraction: decode vs inference, matmul peak, what X3D-M costs per hour of video.
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE xtas_ml ${OpenCV_LIBS})
target_include_directories(bench_extract PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(bench_extract PRIVATE ${XTAS_WARNING_FLAGS})

# Inference on a 100k-frame stream and the workbench's split inference: time and peak memory.
add_executable(bench_inference bench_inference.cpp)
target_link_libraries(bench_inference PRIVATE xtas_ui xtas_synth)
target_compile_definitions(bench_inference PRIVATE XTAS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(bench_inference PRIVATE ${XTAS_WARNING_FLAGS})

# Data-layer benchmarks (Google Benchmark).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench/ is skipped (apt install libbenchmark-dev)")
  return()
endif()
add_executable(bench_data bench_data.cpp)
target_link_libraries(bench_data PRIVATE xtas_synth benchmark::benchmark)
target_compile_options(bench_data PRIVATE ${XTAS_WARNING_FLAGS})
# Timeline paint time on a 100k-frame stream (the workbench must stay smooth on long streams).
add_executable(bench_timeline bench_timeline.cpp)
target_link_libraries(bench_timeline PRIVATE xtas_ui benchmark::benchmark)
target_compile_options(bench_timeline PRIVATE ${XTAS_WARNING_FLAGS})
# Live mode: the streaming engine and the intention tracker, per frame.
add_executable(bench_live bench_live.cpp)
target_link_libraries(bench_live PRIVATE xtas_ml xtas_synth benchmark::benchmark)
target_compile_options(bench_live PRIVATE ${XTAS_WARNING_FLAGS})
# The synthetic scene renderer, per frame and view.
add_executable(bench_scene bench_scene.cpp)
target_link_libraries(bench_scene PRIVATE xtas_synth ${OpenCV_LIBS} benchmark::benchmark)
target_include_directories(bench_scene PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(bench_scene PRIVATE ${XTAS_WARNING_FLAGS})
