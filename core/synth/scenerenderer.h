#pragma once
// SceneRenderer: draws the frames of a synthetic demonstration video. A procedurally drawn
// workbench scene (table, parts tray, the toy car being assembled, a gripper or a hand) whose
// content follows the frame labels: parts are carried from the tray and appear on the car as the
// actions complete. Action names are never printed on the frame. Each view (left/right wrist
// camera, or the single egocentric hand camera) sees the same world from its own viewpoint.
// OpenCV types appear here, so only core/synth sources and tests include this header.

#include "data/segments.h"
#include "data/vocabulary.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>

namespace xtas {

enum class SceneDomain { Hand, Robot };
enum class SceneView { Single, Left, Right };

struct SceneSpec {
    SceneDomain domain = SceneDomain::Robot;
    SceneView view = SceneView::Left;
    std::uint64_t seed = 0; // small per-demonstration variation (layout, colours, jitter)
    int width = 320;
    int height = 240;
};

class SceneRenderer {
public:
    // `demoLabels` are the labels of the whole demonstration timeline (frame 0 .. T-1) with ids of
    // `vocabulary`, which must use the toy-car action names (Vocabulary::toyCarAssembly()).
    SceneRenderer(const Vocabulary &vocabulary, FrameLabels demoLabels, SceneSpec spec);
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer &) = delete;
    SceneRenderer &operator=(const SceneRenderer &) = delete;

    int frameCount() const;
    // Draws demonstration frame `t` (0 <= t < frameCount()) as an 8-bit BGR image of the spec's
    // size. Deterministic: the same t gives the same image.
    void render(int t, cv::Mat &bgr) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace xtas
