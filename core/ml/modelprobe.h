#pragma once
// Plain-C++ access to a freshly initialised model and to the loss, for tests and benchmarks that
// must not include torch: parameter counts, per-stage output shapes, batched versus one-by-one
// inference, and the loss of given logits.

#include "data/npy.h"
#include "data/segments.h"
#include "ml/modelconfig.h"
#include "ml/trainrecipe.h"

#include <QString>

#include <cstdint>
#include <vector>

namespace xtas::probe {

// Parameters of the torch model built from `config` (to compare with ModelConfig::parameterCount).
qint64 instantiatedParameters(const ModelConfig &config);

// (C, T) of every stage for one sequence of T frames.
std::vector<std::pair<int, int>> stageShapes(const ModelConfig &config, int frames);

// Last-stage logits (eval mode) of each sequence, computed one by one or as one zero-padded
// masked batch, from a model initialised with `seed`.
std::vector<FloatMatrix> lastStageLogits(const ModelConfig &config, std::uint64_t seed,
                                         const std::vector<FloatMatrix> &features, bool batched);

// The training loss of one video's stage logits ((C, T) each), or of several videos as one
// padded batch (the mean of the per-video losses).
double loss(const std::vector<std::vector<FloatMatrix>> &videoStageLogits, const std::vector<FrameLabels> &targets,
            const std::vector<float> &classWeights, const TrainRecipe &recipe);

// Writes the weights of a model built from `config` converted to `dtype` ("float16" or
// "float64") to `path`, as another program might have saved them (tests of the loader).
bool saveWeightsAs(const ModelConfig &config, const QString &dtype, const QString &path);

// Writes, as a pickle that Python's torch.load reads, a dict of a model built from `config` with
// `seed`: its parameters by name, "input" (1, D, T) and "stage<k>" the eval-mode logits of every
// stage, for a cross-check against an independent PyTorch implementation.
bool saveReferenceCase(const ModelConfig &config, std::uint64_t seed, const FloatMatrix &features, const QString &path);

// Dropout in training applied to `values` (all ones) with `masks` "torch" or "fast", after
// torch::manual_seed(seed): the output (each element 0 or 1 / (1 - p)).
std::vector<float> trainingDropout(const QString &masks, double p, int values, std::uint64_t seed);

// The BiLSTM's fused recurrence (ml/fusedlstm.h) against torch's LSTM on the same weights and
// input, a batch of `batch` unpadded videos of `frames` frames, in training mode with the same
// seed before each pass (dropout then draws the same masks at batch 1) and in inference: the
// largest absolute differences of the logits, and of the gradients of the input and of all
// parameters (of a fixed random linear function of the logits), each relative to the largest
// magnitude of torch's value. Also whether the fused pass gives the same logits and parameter
// gradients without a gradient for the input (the first layer's case in training), and no
// gradient for a frozen recurrent weight with the others unchanged.
struct RecurrenceCheck {
    double logits = 0, inputGradient = 0, parameterGradient = 0, inferenceLogits = 0;
    bool fusedRan = false, referenceRan = false; // each pass took the path it was meant to
    bool inputGradientIrrelevant = false, frozenWeightRespected = false;
};
RecurrenceCheck fusedRecurrenceAgainstTorch(const ModelConfig &config, std::uint64_t seed, int batch, int frames);

// Seconds of one training step (forward, backward) of the BiLSTM on one video of `frames`
// frames, fused or through torch's LSTM: the fastest of `repeats` (bench/bench_lstm).
double bilstmStepSeconds(const ModelConfig &config, int frames, bool fused, int repeats);

// The MS-TCN family's dilated convolution (ml/gemmconv.h) against torch's conv1d on the same
// random input (B, C, T), weight (O, C, 3) and bias: the largest absolute differences of the
// output and of the gradients of the input, weight and bias (of a fixed random linear function
// of the output), each relative to the largest magnitude of torch's value. Also whether the
// other gradients stay the same when the weight or the input needs none (a frozen layer, the
// first layer), and whether the pass left the bias parameter as it was.
struct ConvolutionCheck {
    double output = 0, inputGradient = 0, weightGradient = 0, biasGradient = 0;
    bool partialGradientsAgree = false, biasUnchanged = false;
};
ConvolutionCheck dilatedConvolutionAgainstTorch(int batch, int channels, int outputs, int frames, int dilation, bool causal,
                                                std::uint64_t seed);

// ml/gemmconv.h's pointwise convolution at batch 1 against the composition it replaces,
// torch::addmm(bias.unsqueeze(1), W, x[0]).unsqueeze(0): whether the output and the input,
// weight and bias gradients are the same bits, also with a frozen weight and without an input
// gradient. `transposed`: the input a transposed view (column-major frames).
bool pointwiseConvolutionEqualsAddmm(int channels, int outputs, int frames, bool transposed, std::uint64_t seed);

// One training step of a model built from `config` with `seed` (dropout off) on one random
// video of `frames` frames (padded: a batch of two, the second a third shorter and zero-padded),
// through ml/gemmconv.h's convolutions and through torch's conv1d,
// with a fixed random linear function of every stage's logits as the loss: the loss's relative
// difference and the largest relative difference of any parameter gradient.
struct TrainingStepCheck {
    double loss = 0, parameterGradient = 0;
};
TrainingStepCheck trainingStepAgainstReferenceConvolution(const ModelConfig &config, std::uint64_t seed, int frames, bool padded);

// The fused end of a layer in training, ml/dropoutresidual.h's x + dropout(f), against the
// composition x + torch::dropout(f, p, true) (masks "torch") or x + fastDropout(f, p) ("fast")
// with the same seed and then 333 draws before each (the engine mid-way through its state):
// whether each pass took its path, whether the output, the gradients of x and f (of a fixed
// random linear function of the output) and the generator's next draw are the same bits, and the
// fraction of f's gradient that the masks dropped. `transposed` gives x and f as non-contiguous views.
struct DropoutResidualCheck {
    bool fusedRan = false, referenceRan = false;
    bool sameOutput = false, sameInputGradient = false, sameBranchGradient = false, sameNextDraw = false;
    double droppedFraction = 0;
};
// Whether this build's fused layer end replays torch's masks (ml/dropoutresidual.h).
bool replaysTorchMasks();
DropoutResidualCheck fusedDropoutResidualAgainstComposition(const QString &masks, double p, int batch, int channels, int frames,
                                                           bool transposed, std::uint64_t seed);

// torch's conv1d in every MS-TCN-family convolution of this process (true) or the matrix
// products of ml/gemmconv.h (false, the default): bench_engine times both in one run.
void setReferenceConvolutions(bool on);

// The composition x + dropout(f) in every MS-TCN-family layer of this process (true) or
// ml/dropoutresidual.h's fused pass (false, the default): the same bits, bench_engine times both.
void setReferenceDropout(bool on);

} // namespace xtas::probe
