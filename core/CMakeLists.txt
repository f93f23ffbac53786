# xtas_core: the headless library (no QtWidgets). Torch headers appear only in ml/ sources.
add_library(xtas_core STATIC
  common/expected.h
  common/atomicfile.h common/atomicfile.cpp
  common/textio.h common/textio.cpp
  common/jsonnumber.h
  common/chart.h common/chart.cpp
  data/vocabulary.h data/vocabulary.cpp
  data/segments.h data/segments.cpp
  data/npy.h data/npy.cpp
  data/finitecheck.h data/finitecheck.cpp
  data/labelfile.h data/labelfile.cpp
  data/splitbundle.h data/splitbundle.cpp
  data/dataset.h data/dataset.cpp
  data/datasetmanifest.h data/datasetmanifest.cpp
  data/annotationdocument.h data/annotationdocument.cpp
  data/validator.h data/validator.cpp
  data/segmentcsvimport.h data/segmentcsvimport.cpp
  interchange/labeltrack.h interchange/labeltrack.cpp
  interchange/eaffile.h interchange/eaffile.cpp
  interchange/segmenttables.h interchange/segmenttables.cpp
  interchange/streamtracks.h interchange/streamtracks.cpp
  annotation/segmentedits.h annotation/segmentedits.cpp
  annotation/segmenttrackmodel.h annotation/segmenttrackmodel.cpp
  annotation/annotationeditor.h annotation/annotationeditor.cpp
  annotation/recoverystore.h annotation/recoverystore.cpp
  annotation/playbackclock.h annotation/playbackclock.cpp
  review/streamoverlay.h review/streamoverlay.cpp
  review/predictionsinfo.h review/predictionsinfo.cpp
  annotation/annotationworkspace.h annotation/annotationworkspace.cpp
  review/reviewqueue.h review/reviewqueue.cpp
  session/workbenchsession.h session/workbenchsession.cpp
  jobs/job.h jobs/job.cpp
  jobs/threadjob.h jobs/threadjob.cpp
  jobs/processjob.h jobs/processjob.cpp
  jobs/trainprogress.h jobs/trainprogress.cpp
  jobs/jobqueue.h jobs/jobqueue.cpp
  settings/workbenchsettings.h settings/workbenchsettings.cpp
  eval/metrics.h eval/metrics.cpp
  eval/folderscoring.h eval/folderscoring.cpp
  eval/agreement.h eval/agreement.cpp
  eval/seedstats.h
  uncertainty/temperaturescaling.h uncertainty/temperaturescaling.cpp
  uncertainty/conformal.h uncertainty/conformal.cpp
  uncertainty/calibratedframes.h uncertainty/calibratedframes.cpp
  uncertainty/predictionfolder.h uncertainty/predictionfolder.cpp
  uncertainty/conformalstudy.h uncertainty/conformalstudy.cpp
  vlm/answerparser.h vlm/answerparser.cpp
  vlm/flagging.h vlm/flagging.cpp
  vlm/contextwindow.h vlm/contextwindow.cpp
  vlm/prompts.h vlm/prompts.cpp
  vlm/acceptance.h vlm/acceptance.cpp
  vlm/vlmclient.h vlm/vlmclient.cpp
  vlm/vlmcorrection.h vlm/vlmcorrection.cpp
  media/videoprobe.h media/videoprobe.cpp
  media/videoframereader.h media/videoframereader.cpp
  media/clipsampler.h media/clipsampler.cpp
  intent/durationmodel.h intent/durationmodel.cpp
  intent/mistake.h intent/mistake.cpp
  intent/taskmodel.h intent/taskmodel.cpp intent/tasklearner.cpp
  intent/taskprogress.h intent/taskprogress.cpp
  intent/nextaction.h intent/nextaction.cpp
  intent/segmentstream.h intent/segmentstream.cpp
  intent/mistakedetector.h intent/mistakedetector.cpp
  intent/mistakeevaluation.h intent/mistakeevaluation.cpp
  intent/mistakerun.h intent/mistakerun.cpp
  intent/onlinefilter.h
  intent/intenttracker.h intent/intenttracker.cpp
  intent/anticipation.h intent/anticipation.cpp
  intent/framepacer.h
  experiments/experimentplan.h experiments/experimentplan.cpp
  experiments/parallelplanrunner.h experiments/parallelplanrunner.cpp
)
target_include_directories(xtas_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(xtas_core PUBLIC Qt6::Core Qt6::Gui Qt6::Network PRIVATE ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(xtas_core PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(xtas_core PRIVATE ${XTAS_WARNING_FLAGS})

# xtas_synth: the synthetic dataset generator (task grammar, features, OpenCV-drawn videos). Its
# own target, so the workbench and the other tools do not link the renderer.
add_library(xtas_synth STATIC
  synth/synthconfig.h synth/synthconfig.cpp
  synth/taskgrammar.h synth/taskgrammar.cpp
  synth/featuregenerator.h synth/featuregenerator.cpp
  synth/scenerenderer.h synth/scenerenderer.cpp
  synth/synthesizer.h synth/synthesizer.cpp
)
target_link_libraries(xtas_synth PUBLIC xtas_core PRIVATE ${OpenCV_LIBS} Eigen3::Eigen)
target_include_directories(xtas_synth PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(xtas_synth PRIVATE ${XTAS_WARNING_FLAGS})

# xtas_ml: LibTorch models, loss, training, inference. The only target that sees torch headers;
# its public headers (modelconfig, trainrecipe, modelbundle, trainingset, trainer, segmenter) are
# plain C++ so the rest of the project links it without compiling torch.
find_package(Torch REQUIRED)
add_library(xtas_ml STATIC
  ml/modelconfig.h ml/modelconfig.cpp
  ml/trainrecipe.h
  ml/modelbundle.h ml/modelbundle.cpp
  ml/trainingset.h ml/trainingset.cpp
  ml/trainer.h ml/trainer.cpp
  ml/segmenter.h ml/segmenter.cpp
  ml/streamingsegmenter.h ml/streamingsegmenter.cpp
  ml/intentinference.h ml/intentinference.cpp
  ml/bundlecalibration.h ml/bundlecalibration.cpp
  ml/segmentationnet.h ml/segmentationnet.cpp
  ml/asformernet.h ml/asformernet.cpp
  ml/bilstmnet.h ml/bilstmnet.cpp
  ml/fusedlstm.h ml/fusedlstm.cpp
  ml/gemmconv.h ml/gemmconv.cpp
  ml/dropoutresidual.h ml/dropoutresidual.cpp
  ml/torchmasks.h ml/torchmasks_body.inc ml/torchmasks.cpp
  ml/segmentationloss.h ml/segmentationloss.cpp
  ml/torchutil.h ml/torchutil.cpp
  ml/modelprobe.h ml/modelprobe.cpp
  ml/splitinference.h ml/splitinference.cpp
  ml/overlaypredictor.h ml/overlaypredictor.cpp
  ml/featureextractor.h ml/featureextractor.cpp
  ml/x3dops.h ml/x3dops.cpp
  ml/x3dkernels.h ml/x3dkernels.cpp
  ml/backboneprobe.h ml/backboneprobe.cpp
  ml/device.h ml/device.cpp
  experiments/trainedbundle.h experiments/trainedbundle.cpp
  experiments/transferexperiment.h experiments/transferexperiment.cpp
  experiments/conformalexperiment.h experiments/conformalexperiment.cpp
  experiments/intentionexperiment.h experiments/intentionexperiment.cpp
  experiments/architectureexperiment.h experiments/architectureexperiment.cpp
  experiments/mistakesexperiment.h experiments/mistakesexperiment.cpp
)
target_link_libraries(xtas_ml PUBLIC xtas_core PRIVATE ${TORCH_LIBRARIES} Eigen3::Eigen)
target_compile_options(xtas_ml PRIVATE ${XTAS_WARNING_FLAGS})
# torch/torch.h costs ~20 s and 1.5 GB per file: compile it once.
target_precompile_headers(xtas_ml PRIVATE <torch/torch.h>)
# torch's dropout masks drawn with AVX-512 where the CPU has it (chosen at run time, the same bytes
# either way): the one file built for it, without the baseline-built precompiled header.
set_source_files_properties(ml/torchmasks.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang"
   AND NOT CMAKE_CXX_COMPILER_FRONTEND_VARIANT STREQUAL "MSVC" AND NOT CMAKE_OSX_ARCHITECTURES MATCHES ";")
  target_sources(xtas_ml PRIVATE ml/torchmasks_avx512.cpp)
  set_source_files_properties(ml/torchmasks_avx512.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                              COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq")
  target_compile_definitions(xtas_ml PRIVATE XTAS_TORCHMASKS_AVX512)
  # The X3D kernels likewise (ml/x3dkernels.h): AVX-512F where the CPU has it.
  target_sources(xtas_ml PRIVATE ml/x3dkernels_avx512.cpp)
  set_source_files_properties(ml/x3dkernels_avx512.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS "-mavx512f")
  target_compile_definitions(xtas_ml PRIVATE XTAS_X3DKERNELS_AVX512)
endif()
set_source_files_properties(ml/x3dkernels.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# at::parallel_for is an OpenMP loop in the header, serial in a file built without OpenMP: the X3D
# ops and the BiLSTM (its two directions) are built with it (and so without the precompiled
# header) and run on torch's threads, the same libgomp that libtorch uses. Eigen would parallelise
# its own products under OpenMP as well: not in the BiLSTM. dropoutresidual.cpp stays serial:
# built with OpenMP, MS-TCN++ training ran 30% slower on one thread (README, Benchmarks).
find_package(OpenMP REQUIRED COMPONENTS CXX)
set_source_files_properties(ml/x3dops.cpp ml/fusedlstm.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                            COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
set_source_files_properties(ml/fusedlstm.cpp PROPERTIES COMPILE_DEFINITIONS EIGEN_DONT_PARALLELIZE)
target_link_libraries(xtas_ml PRIVATE ${OpenMP_CXX_LIBRARIES})
