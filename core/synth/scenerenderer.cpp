#include "synth/scenerenderer.h"

// How the scene is built (all geometry in "world units", about one pixel of a 320x240 frame at
// zoom 1):
// - The world is a tabletop seen from above. A parts tray sits on the left, the car is built on
//   the right, the effector (robot gripper or human hand) comes in from the robot's base above the
//   table or from the operator's side below it.
// - The labels are walked once at construction: for every segment the world state at its start
//   (what has been assembled, what is held) and the effector pose at its start are stored. A frame
//   evaluates its own segment at phase phi = (t - start) / length, so render(t) depends on t only.
// - Every view is a 2-D affine camera of the same world; shapes are transformed point by point and
//   drawn straight into the frame with sub-pixel OpenCV primitives (no image warps), which keeps a
//   frame well under a millisecond.

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace xtas {

namespace {

using P = cv::Point2f;
constexpr float kPi = 3.14159265358979f;

float clamp01(float x) { return x < 0.f ? 0.f : (x > 1.f ? 1.f : x); }
float smooth(float x)
{
    x = clamp01(x);
    return x * x * (3.f - 2.f * x);
}
// Progress of phi through the phase [a, b), clamped to [0, 1].
float phase(float phi, float a, float b) { return clamp01((phi - a) / (b - a)); }
float lerpf(float a, float b, float u) { return a + (b - a) * u; }
P lerpp(P a, P b, float u) { return a + (b - a) * u; }
float norm2(P p) { return std::sqrt(p.x * p.x + p.y * p.y); }
// The angle in (-pi, pi] equivalent to `a`.
float wrapAngle(float a) { return a - 2.f * kPi * std::floor((a + kPi) / (2.f * kPi)); }
P rotp(P p, float ang)
{
    const float c = std::cos(ang), s = std::sin(ang);
    return {c * p.x - s * p.y, s * p.x + c * p.y};
}

std::uint64_t mix64(std::uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}
// A deterministic value in [-1, 1] for (seed, channel, i).
float hashUnit(std::uint64_t seed, int channel, std::int64_t i)
{
    const std::uint64_t h = mix64(seed ^ mix64(std::uint64_t(channel) * 0x632be59bd9b4e019ULL ^ mix64(std::uint64_t(i))));
    return float(double(h >> 11) * (2.0 / 9007199254740992.0) - 1.0);
}
// Smooth value noise in [-1, 1]: a function of t alone (no state), varying over `period` frames.
float smoothNoise(std::uint64_t seed, int channel, float t, float period)
{
    const float x = t / period;
    const float f = std::floor(x);
    const auto i = std::int64_t(f);
    return lerpf(hashUnit(seed, channel, i), hashUnit(seed, channel, i + 1), smooth(x - f));
}

// 2-D affine map x' = [a b; c d] x + t.
struct Aff {
    float a = 1, b = 0, c = 0, d = 1, tx = 0, ty = 0;
    P operator()(P p) const { return {a * p.x + b * p.y + tx, c * p.x + d * p.y + ty}; }
    P linear(P p) const { return {a * p.x + b * p.y, c * p.x + d * p.y}; }
    Aff operator*(const Aff &o) const
    {
        Aff r;
        r.a = a * o.a + b * o.c;
        r.b = a * o.b + b * o.d;
        r.c = c * o.a + d * o.c;
        r.d = c * o.b + d * o.d;
        r.tx = a * o.tx + b * o.ty + tx;
        r.ty = c * o.tx + d * o.ty + ty;
        return r;
    }
    float meanScale() const { return std::sqrt(std::fabs(a * d - b * c)); }
    static Aff translate(P t)
    {
        Aff r;
        r.tx = t.x;
        r.ty = t.y;
        return r;
    }
    static Aff rotate(float ang)
    {
        Aff r;
        const float cs = std::cos(ang), sn = std::sin(ang);
        r.a = cs;
        r.b = -sn;
        r.c = sn;
        r.d = cs;
        return r;
    }
    static Aff scale(float sx, float sy)
    {
        Aff r;
        r.a = sx;
        r.d = sy;
        return r;
    }
    // Translate to `at`, rotate by `ang`, scale uniformly by `s`.
    static Aff place(P at, float ang, float s = 1.f) { return translate(at) * rotate(ang) * scale(s, s); }
};

// Unit-circle tables for the polygon approximations of ellipses.
struct CircleTable {
    int n;
    std::array<P, 40> pts;
};
const CircleTable &circleTable(int which)
{
    static const std::array<CircleTable, 4> tables = [] {
        std::array<CircleTable, 4> out{};
        const int sizes[4] = {10, 16, 24, 36};
        for (int k = 0; k < 4; ++k) {
            out[k].n = sizes[k];
            for (int i = 0; i < sizes[k]; ++i) {
                const float ang = 2.f * kPi * float(i) / float(sizes[k]);
                out[k].pts[i] = {std::cos(ang), std::sin(ang)};
            }
        }
        return out;
    }();
    return tables[std::size_t(which)];
}

using Color = cv::Scalar; // BGR

Color shade(const Color &c, float f) { return {c[0] * f, c[1] * f, c[2] * f}; }

// Draws local-coordinate shapes through an affine map with sub-pixel, anti-aliased primitives.
class Canvas {
public:
    static constexpr int kShift = 4;
    static constexpr float kOne = 16.f;
    static constexpr int kMaxPts = 64;

    Canvas(cv::Mat &img, const Aff &T, const cv::Vec3f &tint) : m_img(&img), m_T(T), m_tint(tint) {}
    Canvas with(const Aff &local) const
    {
        Canvas c(*this);
        c.m_T = m_T * local;
        return c;
    }
    const Aff &transform() const { return m_T; }

    Color col(const Color &c) const { return {c[0] * m_tint[0], c[1] * m_tint[1], c[2] * m_tint[2]}; }

    // A convex polygon, filled, with an optional 1-px outline.
    void convex(const P *pts, int n, const Color &fill, const Color *edge = nullptr) const
    {
        std::array<cv::Point, kMaxPts> buf;
        n = std::min(n, kMaxPts);
        for (int i = 0; i < n; ++i)
            buf[std::size_t(i)] = ip(pts[i]);
        cv::fillConvexPoly(*m_img, buf.data(), n, col(fill), cv::LINE_AA, kShift);
        if (edge) {
            const cv::Point *p = buf.data();
            cv::polylines(*m_img, &p, &n, 1, true, col(*edge), 1, cv::LINE_AA, kShift);
        }
    }
    void rect(float x0, float y0, float x1, float y1, const Color &fill, const Color *edge = nullptr) const
    {
        const P pts[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        convex(pts, 4, fill, edge);
    }
    void roundRect(float x0, float y0, float x1, float y1, float r, const Color &fill, const Color *edge = nullptr) const
    {
        r = std::min({r, (x1 - x0) * 0.5f, (y1 - y0) * 0.5f});
        std::array<P, 20> pts;
        const P centers[4] = {{x1 - r, y1 - r}, {x0 + r, y1 - r}, {x0 + r, y0 + r}, {x1 - r, y0 + r}};
        int n = 0;
        for (int k = 0; k < 4; ++k)
            for (int i = 0; i < 5; ++i) {
                const float ang = kPi * 0.5f * (float(k) + float(i) / 4.f);
                pts[std::size_t(n++)] = centers[k] + P(std::cos(ang), std::sin(ang)) * r;
            }
        convex(pts.data(), n, fill, edge);
    }
    void ellipse(P c, float ax, float ay, float ang, const Color &fill, const Color *edge = nullptr) const
    {
        const float px = std::max(ax, ay) * m_T.meanScale();
        const CircleTable &tab = circleTable(px < 3.f ? 0 : px < 8.f ? 1 : px < 20.f ? 2 : 3);
        std::array<P, 40> pts;
        const float cs = std::cos(ang), sn = std::sin(ang);
        for (int i = 0; i < tab.n; ++i) {
            const float x = tab.pts[std::size_t(i)].x * ax, y = tab.pts[std::size_t(i)].y * ay;
            pts[std::size_t(i)] = {c.x + cs * x - sn * y, c.y + sn * x + cs * y};
        }
        convex(pts.data(), tab.n, fill, edge);
    }
    void circle(P c, float r, const Color &fill, const Color *edge = nullptr) const { ellipse(c, r, r, 0.f, fill, edge); }
    // A thick segment with round ends (a rod, a finger, an arm link).
    void stadium(P a, P b, float w, const Color &fill, const Color *edge = nullptr) const
    {
        const P d = b - a;
        const float l = norm2(d);
        const float ang = l > 1e-4f ? std::atan2(d.y, d.x) : 0.f;
        const float r = w * 0.5f;
        std::array<P, 18> pts;
        int n = 0;
        for (int i = 0; i <= 8; ++i) { // cap around b
            const float t = ang - kPi * 0.5f + kPi * float(i) / 8.f;
            pts[std::size_t(n++)] = b + P(std::cos(t), std::sin(t)) * r;
        }
        for (int i = 0; i <= 8; ++i) { // cap around a
            const float t = ang + kPi * 0.5f + kPi * float(i) / 8.f;
            pts[std::size_t(n++)] = a + P(std::cos(t), std::sin(t)) * r;
        }
        convex(pts.data(), n, fill, edge);
    }
    void line(P a, P b, const Color &c) const { cv::line(*m_img, ip(a), ip(b), col(c), 1, cv::LINE_AA, kShift); }
    void polyline(const P *pts, int n, const Color &c) const
    {
        std::array<cv::Point, kMaxPts> buf;
        n = std::min(n, kMaxPts);
        for (int i = 0; i < n; ++i)
            buf[std::size_t(i)] = ip(pts[i]);
        const cv::Point *p = buf.data();
        cv::polylines(*m_img, &p, &n, 1, false, col(c), 1, cv::LINE_AA, kShift);
    }
    // Darkens a convex polygon by `alpha` (a soft shadow on whatever is already drawn).
    void shadow(const P *pts, int n, float alpha) const
    {
        std::array<cv::Point, kMaxPts> buf;
        n = std::min(n, kMaxPts);
        int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = std::numeric_limits<int>::min(), y1 = x1;
        for (int i = 0; i < n; ++i) {
            buf[std::size_t(i)] = ip(pts[i]);
            x0 = std::min(x0, buf[std::size_t(i)].x);
            y0 = std::min(y0, buf[std::size_t(i)].y);
            x1 = std::max(x1, buf[std::size_t(i)].x);
            y1 = std::max(y1, buf[std::size_t(i)].y);
        }
        const cv::Rect box = cv::Rect(cv::Point(x0 >> kShift, y0 >> kShift), cv::Point((x1 >> kShift) + 2, (y1 >> kShift) + 2))
                             & cv::Rect(0, 0, m_img->cols, m_img->rows);
        if (box.width <= 0 || box.height <= 0)
            return;
        cv::Mat roi = (*m_img)(box);
        cv::Mat dark = roi.clone();
        const cv::Point off(box.x << kShift, box.y << kShift);
        for (int i = 0; i < n; ++i)
            buf[std::size_t(i)] -= off;
        cv::fillConvexPoly(dark, buf.data(), n, cv::Scalar(0, 0, 0), cv::LINE_AA, kShift);
        cv::addWeighted(roi, 1.0 - double(alpha), dark, double(alpha), 0.0, roi);
    }
    void shadowEllipse(P c, float ax, float ay, float ang, float alpha) const
    {
        const CircleTable &tab = circleTable(2);
        std::array<P, 40> pts;
        for (int i = 0; i < tab.n; ++i)
            pts[std::size_t(i)] = c + rotp({tab.pts[std::size_t(i)].x * ax, tab.pts[std::size_t(i)].y * ay}, ang);
        shadow(pts.data(), tab.n, alpha);
    }

private:
    cv::Point ip(P p) const
    {
        const P q = m_T(p);
        return {cvRound(q.x * kOne), cvRound(q.y * kOne)};
    }
    cv::Mat *m_img;
    Aff m_T;
    cv::Vec3f m_tint;
};

enum class Act {
    Idle, PickChassis, PlaceChassis, PickAxle, InsertAxle, PickWheel, MountWheel, PickBolt, InsertBolt,
    PickScrewdriver, ScrewBolt, PlaceScrewdriver, PickBattery, InsertBattery, CloseCover, PickBody,
    AlignBody, PlaceBody, FastenClip, FlipCar, InspectCar, AdjustPart, Unknown
};
constexpr const char *kActNames[] = {
    "idle", "pick_chassis", "place_chassis", "pick_axle", "insert_axle", "pick_wheel", "mount_wheel",
    "pick_bolt", "insert_bolt", "pick_screwdriver", "screw_bolt", "place_screwdriver", "pick_battery",
    "insert_battery", "close_cover", "pick_body", "align_body", "place_body", "fasten_clip", "flip_car",
    "inspect_car", "adjust_part"};
static_assert(sizeof(kActNames) / sizeof(kActNames[0]) == std::size_t(Act::Unknown), "one name per action");

enum Part { NoPart = -1, Chassis = 0, Axle, Wheel, Bolt, Screwdriver, Battery, Body, Clip, PartCount };
constexpr int kCapacity[PartCount] = {1, 2, 4, 4, 1, 1, 1, 4};

int pickedPart(Act a)
{
    switch (a) {
    case Act::PickChassis: return Chassis;
    case Act::PickAxle: return Axle;
    case Act::PickWheel: return Wheel;
    case Act::PickBolt: return Bolt;
    case Act::PickBattery: return Battery;
    case Act::PickBody: return Body;
    default: return NoPart;
    }
}
int placedPart(Act a)
{
    switch (a) {
    case Act::PlaceChassis: return Chassis;
    case Act::InsertAxle: return Axle;
    case Act::MountWheel: return Wheel;
    case Act::InsertBolt: return Bolt;
    case Act::InsertBattery: return Battery;
    case Act::PlaceBody: return Body;
    case Act::FastenClip: return Clip;
    default: return NoPart;
    }
}

// What has been assembled and what the effector holds.
struct World {
    std::array<int, PartCount> placed{}; // on the car (Screwdriver unused)
    int screwed = 0;                     // bolts tightened
    int turns = 0;                       // completed flip_car (half turns of the car)
    bool coverClosed = false;
    int held = NoPart;   // the part in the gripper / fingers
    bool tool = false;   // the screwdriver is held
    int lastPart = NoPart; // the part adjust_part works on
    int lastIndex = 0;
};

// The effector: grasp point, opening, height above the table, and the carried part's pose.
struct Pose {
    P g;
    float open = 0.6f;  // 0 closed .. 1 wide open
    float lift = 0.5f;  // 0 on the table .. 1 high (drawn larger, shadow further away)
    float rot = 0.f;    // world angle of the carried part
    float morph = 0.f;  // 0: the part as it lies in the tray, 1: as it sits on the car (wheels)
};

// Everything one frame shows.
struct Frame {
    World w;
    Pose pose;
    float cover = 0.f;   // lid: 0 open .. 1 closed
    float turn = 0.f;    // progress of a car flip in progress
    float carLift = 0.f;
    int jigglePart = NoPart;
    int jiggleIndex = 0;
    P jiggle{0.f, 0.f};  // car-local offset of the adjusted part
    float spin = 0.f;    // screwdriver rotation
    bool screwing = false;
    float zoom = 0.f;    // extra camera zoom (inspection)
    float focus = 0.f;   // extra pull of the camera towards the car
};

// --- Part geometry, in each part's own local frame --------------------------------------------

// Car-local positions.
constexpr float kAxleX = 30.f;
const P kWheelPos[4] = {{kAxleX, -31.f}, {-kAxleX, -31.f}, {kAxleX, 31.f}, {-kAxleX, 31.f}};
const P kBoltPos[4] = {{-20.f, -14.f}, {20.f, -14.f}, {20.f, 14.f}, {-20.f, 14.f}};
const P kClipPos[4] = {{-26.f, -21.f}, {26.f, 21.f}, {26.f, -21.f}, {-26.f, 21.f}};
constexpr float kScrewdriverTip = 46.f; // from the handle centre along the tool
// Tray-local slots of the small parts.
const P kTrayClip[4] = {{126.f, 124.f}, {146.f, 124.f}, {126.f, 138.f}, {146.f, 138.f}};
const P kTrayBolt[4] = {{129.f, 162.f}, {147.f, 162.f}, {129.f, 178.f}, {147.f, 178.f}};

P carLocal(int part, int k)
{
    k = std::clamp(k, 0, kCapacity[part] - 1);
    switch (part) {
    case Axle: return {k == 0 ? kAxleX : -kAxleX, 0.f};
    case Wheel: return kWheelPos[k];
    case Bolt: return kBoltPos[k];
    case Clip: return kClipPos[k];
    default: return {0.f, 0.f};
    }
}
float carLocalAngle(int part) { return part == Axle ? kPi * 0.5f : 0.f; }

struct Palette {
    Color wall, table, tableLine, trayRim, trayFloor, trayRecess;
    Color chassis, body, glass, metal, rubber, bolt, boltTight, handle, battery, clip;
    Color gripper, gripperDark, skin, sleeve;
};

const Color kDark(28, 28, 30);

} // namespace

struct SceneRenderer::Impl {
    SceneSpec spec;
    Segments segments;
    std::vector<Act> acts;         // per segment
    std::vector<World> startWorld; // per segment
    std::vector<Pose> startPose;   // per segment
    int frames = 0;

    // Layout and look (from the seed).
    P trayOrigin;
    float trayAngle = 0.f;
    P carCenter;
    float carAngle = 0.f;
    P home;
    P base; // where the arm / forearm comes from
    Palette pal;
    cv::Vec3f tint{1.f, 1.f, 1.f};
    // Camera.
    P viewBase;
    float viewZoom = 1.f, viewRot = 0.f, viewSquash = 1.f, viewFollow = 0.3f;
    cv::Mat vignette; // subtracted from every frame (lighting falloff)
    std::vector<std::vector<P>> grain; // wood grain (hand domain)

    bool robot() const { return spec.domain == SceneDomain::Robot; }

    // --- layout --------------------------------------------------------------------------------
    Aff trayAff() const { return Aff::place(trayOrigin, trayAngle); }
    static P traySlotLocal(int part, int k)
    {
        switch (part) {
        case Chassis: return {62.f, 32.f};
        case Body: return {62.f, 84.f};
        case Screwdriver: return {140.f, 50.f};
        case Battery: return {140.f, 100.f};
        case Axle: return {62.f, k == 0 ? 121.f : 135.f};
        case Clip: return kTrayClip[std::clamp(k, 0, 3)];
        case Wheel: return {24.f + 27.f * float(std::clamp(k, 0, 3)), 168.f};
        case Bolt: return kTrayBolt[std::clamp(k, 0, 3)];
        default: return {80.f, 100.f};
        }
    }
    float traySlotAngle(int part) const
    {
        if (part == Screwdriver)
            return robot() ? 0.f : kPi; // tip pointing away from the effector's base
        return 0.f;
    }
    P trayWorld(int part, int k) const { return trayAff()(traySlotLocal(part, k)); }
    float trayWorldAngle(int part) const { return trayAngle + traySlotAngle(part); }

    Aff carAff(const Frame &f) const
    {
        const float ang = carAngle + kPi * (float(f.w.turns) + f.turn);
        return Aff::place(carCenter, ang, 1.f + 0.1f * f.carLift);
    }
    P carWorld(const World &w, int part, int k) const
    {
        Frame f;
        f.w = w;
        return carAff(f)(carLocal(part, k));
    }
    float carWorldAngle(const World &w, int part) const
    {
        return carAngle + kPi * float(w.turns) + carLocalAngle(part);
    }
    // Direction from the arm / forearm base to the grasp point.
    P reachDir(P g) const
    {
        const P d = g - base;
        const float l = norm2(d);
        return l > 1e-3f ? d * (1.f / l) : P(0.f, 1.f);
    }
    // Present parts of a kind in the tray, given what is assembled and held.
    static int trayCount(const World &w, int part)
    {
        if (part == Screwdriver)
            return w.tool ? 0 : 1;
        return std::clamp(kCapacity[part] - w.placed[std::size_t(part)] - (w.held == part ? 1 : 0), 0, kCapacity[part]);
    }
    // The tray slot the next pick of `part` takes from (slots empty in order).
    static int nextSlot(const World &w, int part)
    {
        return std::clamp(kCapacity[part] - trayCount(w, part), 0, kCapacity[part] - 1);
    }

    // --- motion --------------------------------------------------------------------------------
    // Moves the grasp point from `from` to `to` over u in [0, 1] with an eased arc.
    static Pose travel(const Pose &from, P to, float u, float liftTo)
    {
        Pose p = from;
        const float e = smooth(u);
        p.g = lerpp(from.g, to, e);
        const float arc = std::min(0.45f, norm2(to - from.g) / 220.f);
        p.lift = lerpf(from.lift, liftTo, e) + arc * std::sin(kPi * clamp01(u));
        return p;
    }

    // Fetches `part` from the tray over phi in [0, end): returns the pose, sets f.w.held when
    // grasped. `from` is the pose at the start.
    Pose fetch(Frame &f, const Pose &from, int part, float phi, float end) const
    {
        const P slot = trayWorld(part, nextSlot(f.w, part));
        Pose p = travel(from, slot, phase(phi, 0.f, end * 0.75f), 0.f);
        p.open = lerpf(from.open, 1.f, smooth(phase(phi, 0.f, end * 0.2f)));
        p.open *= 1.f - smooth(phase(phi, end * 0.75f, end * 0.95f));
        if (phi >= end * 0.88f) {
            if (part == Screwdriver)
                f.w.tool = true;
            else
                f.w.held = part;
            p.rot = trayWorldAngle(part);
            p.morph = 0.f;
        }
        return p;
    }

    Frame evaluate(int si, float phi, float t) const
    {
        Frame f;
        f.w = startWorld[std::size_t(si)];
        const Pose p0 = startPose[std::size_t(si)];
        f.pose = p0;
        f.cover = f.w.coverClosed ? 1.f : 0.f;
        const Act act = acts[std::size_t(si)];
        const P carC = carAff(f)(P(0.f, 0.f));

        const int pick = pickedPart(act);
        const int place = placedPart(act);
        if (pick != NoPart || act == Act::PickScrewdriver) {
            const int part = pick != NoPart ? pick : int(Screwdriver);
            if (part != Screwdriver)
                f.w.held = NoPart; // a part already held goes back to the tray
            f.pose = fetch(f, p0, part, phi, 0.82f);
            f.pose.lift += 0.5f * smooth(phase(phi, 0.82f, 1.f));
            return f;
        }
        if (place != NoPart) {
            const bool have = f.w.held == place;
            if (!have)
                f.w.held = NoPart;
            const int k = std::min(f.w.placed[std::size_t(place)], kCapacity[place] - 1);
            const P target = carWorld(f.w, place, k);
            const float targetAngle = carWorldAngle(f.w, place);
            const float s = have ? 0.f : 0.32f;
            Pose from = p0;
            if (!have) {
                Frame scratch = f; // the grasped pose at the end of the fetch
                from = fetch(scratch, p0, place, s, s);
                f.pose = fetch(f, p0, place, phi, s);
                from.lift = 0.f;
                if (phi < s)
                    return f;
            }
            const float u = phase(phi, s, 0.72f);
            Pose p = travel(from, target, u, 0.35f);
            p.rot = from.rot + wrapAngle(targetAngle - from.rot) * smooth(u);
            p.morph = smooth(u);
            p.lift = lerpf(p.lift, 0.f, smooth(phase(phi, 0.72f, 0.84f)));
            p.open = 0.f;
            if (phi >= 0.85f) {
                f.w.placed[std::size_t(place)] += 1;
                f.w.held = NoPart;
                f.w.lastPart = place;
                f.w.lastIndex = k;
                p.open = smooth(phase(phi, 0.85f, 0.93f));
                const float r = smooth(phase(phi, 0.9f, 1.f));
                p.lift = 0.4f * r;
                p.g = target - reachDir(target) * (8.f * r);
            }
            f.pose = p;
            return f;
        }

        switch (act) {
        case Act::PlaceScrewdriver: {
            const P slot = trayWorld(Screwdriver, 0);
            const bool have = f.w.tool;
            const float s = have ? 0.f : 0.32f;
            Pose from = p0;
            if (!have) {
                Frame scratch = f; // the grasped pose at the end of the fetch
                from = fetch(scratch, p0, Screwdriver, s, s);
                f.pose = fetch(f, p0, Screwdriver, phi, s);
                if (phi < s)
                    return f;
            }
            Pose p = travel(from, slot, phase(phi, s, 0.75f), 0.f);
            p.open = 0.f;
            if (phi >= 0.85f) {
                f.w.tool = false;
                p.open = smooth(phase(phi, 0.85f, 0.93f));
                const float r = smooth(phase(phi, 0.9f, 1.f));
                p.lift = 0.45f * r;
                p.g = slot - reachDir(slot) * (10.f * r);
            }
            f.pose = p;
            return f;
        }
        case Act::ScrewBolt: {
            const int k = std::min(f.w.screwed, kCapacity[Bolt] - 1);
            const P bolt = carWorld(f.w, Bolt, k);
            const bool have = f.w.tool;
            const float s = have ? 0.f : 0.3f;
            Pose from = p0;
            if (!have) {
                Frame scratch = f; // the grasped pose at the end of the fetch
                from = fetch(scratch, p0, Screwdriver, s, s);
                f.pose = fetch(f, p0, Screwdriver, phi, s);
                if (phi < s)
                    return f;
            }
            const P target = bolt - reachDir(bolt) * kScrewdriverTip;
            Pose p = travel(from, target, phase(phi, s, 0.42f), 0.05f);
            p.open = 0.f;
            const float u = phase(phi, 0.45f, 0.92f);
            if (u > 0.f) {
                f.screwing = true;
                f.spin = 2.f * kPi * 3.5f * u;
                p.g = target + reachDir(target) * (1.5f * std::sin(kPi * 7.f * u)); // pushing in
            }
            if (phi >= 0.92f) {
                f.w.screwed += 1;
                f.w.lastPart = Bolt;
                f.w.lastIndex = k;
                p.lift = 0.35f * smooth(phase(phi, 0.92f, 1.f));
            }
            f.pose = p;
            return f;
        }
        case Act::CloseCover: {
            // The lid's free edge, hinged at y = -9 of the battery bay, 18 long.
            const Aff car = carAff(f);
            const auto edge = [&car](float c) { return car(P(0.f, -9.f - 18.f * std::cos(kPi * c) - 1.5f)); };
            const float c0 = f.cover;
            Pose p = travel(p0, edge(c0), phase(phi, 0.f, 0.35f), 0.05f);
            p.open = f.w.held != NoPart ? 0.f : lerpf(p0.open, 0.25f, smooth(phase(phi, 0.f, 0.35f)));
            const float u = phase(phi, 0.35f, 0.85f);
            if (u > 0.f) {
                const float c = std::max(c0, smooth(u));
                f.cover = c;
                p.g = edge(c);
                p.lift = 0.05f + 0.45f * std::sin(kPi * c);
            }
            if (phi >= 0.85f) {
                f.w.coverClosed = true;
                f.cover = 1.f;
                f.w.lastPart = NoPart;
                const float r = smooth(phase(phi, 0.88f, 1.f));
                p.lift = 0.05f + 0.4f * r;
                p.open = lerpf(p.open, 0.6f, r);
            }
            f.pose = p;
            return f;
        }
        case Act::AlignBody: {
            const bool have = f.w.held == Body;
            if (!have)
                f.w.held = NoPart;
            const float s = have ? 0.f : 0.3f;
            Pose from = p0;
            if (!have) {
                Frame scratch = f; // the grasped pose at the end of the fetch
                from = fetch(scratch, p0, Body, s, s);
                f.pose = fetch(f, p0, Body, phi, s);
                from.lift = 0.f;
                if (phi < s)
                    return f;
            }
            const P hover(9.f, -12.f);
            const float u = phase(phi, s, 0.6f);
            Pose p = travel(from, carC + hover, u, 0.55f);
            p.rot = from.rot + wrapAngle(carWorldAngle(f.w, Body) - from.rot) * smooth(u);
            p.morph = smooth(u);
            p.open = 0.f;
            const float a = phase(phi, 0.6f, 1.f);
            if (a > 0.f) {
                const float damp = 1.f - a;
                const float bodyAngle = from.rot + wrapAngle(carWorldAngle(f.w, Body) - from.rot);
                const P wob(3.f * std::sin(2.f * kPi * 2.f * a) * damp, 2.f * std::sin(2.f * kPi * 1.5f * a) * damp);
                p.g = carC + hover * (1.f - smooth(a)) + wob;
                p.lift = 0.55f - 0.1f * smooth(a);
                p.rot = bodyAngle + 0.06f * std::sin(2.f * kPi * a) * damp;
            }
            f.pose = p;
            return f;
        }
        case Act::FlipCar: {
            const P grip(0.f, -24.f);
            Pose p = travel(p0, carAff(f)(grip), phase(phi, 0.f, 0.25f), 0.f);
            p.open = lerpf(p0.open, 0.9f, smooth(phase(phi, 0.f, 0.15f))) * (1.f - smooth(phase(phi, 0.2f, 0.27f)));
            if (f.w.held != NoPart)
                p.open = 0.f;
            const float u = phase(phi, 0.27f, 0.85f);
            if (u > 0.f && phi < 0.85f) {
                f.turn = smooth(u);
                f.carLift = std::sin(kPi * u);
                p.g = carAff(f)(grip);
                p.lift = 0.6f * f.carLift;
            }
            if (phi >= 0.85f) {
                f.w.turns += 1;
                f.turn = 0.f;
                f.carLift = 0.f;
                p.g = carAff(f)(grip);
                const float r = smooth(phase(phi, 0.87f, 1.f));
                p.open = f.w.held != NoPart ? 0.f : 0.7f * r;
                p.lift = 0.45f * r;
                p.g -= reachDir(p.g) * (8.f * r);
            }
            f.pose = p;
            return f;
        }
        case Act::InspectCar: {
            const float R = 54.f;
            const float a0 = -kPi * 0.5f;
            const auto orbit = [&](float a) { return carC + P(R * std::cos(a), 0.8f * R * std::sin(a)); };
            Pose p = travel(p0, orbit(a0), phase(phi, 0.f, 0.2f), 0.6f);
            if (f.w.held == NoPart)
                p.open = lerpf(p0.open, 0.7f, smooth(phase(phi, 0.f, 0.2f)));
            const float u = phase(phi, 0.2f, 0.92f);
            if (u > 0.f) {
                p.g = orbit(a0 + 2.f * kPi * smooth(u));
                p.lift = 0.6f + 0.1f * std::sin(2.f * kPi * u);
            }
            f.zoom = 0.12f * std::sin(kPi * phi);
            f.focus = 0.55f * std::sin(kPi * phi);
            f.pose = p;
            return f;
        }
        case Act::AdjustPart: {
            int part = f.w.lastPart;
            int k = f.w.lastIndex;
            if (part == NoPart || f.w.placed[std::size_t(part)] == 0) {
                part = f.w.placed[Chassis] > 0 ? int(Chassis) : NoPart;
                k = 0;
            }
            const P target = part == NoPart ? carC : carWorld(f.w, part, k);
            Pose p = travel(p0, target, phase(phi, 0.f, 0.35f), 0.f);
            if (f.w.held == NoPart)
                p.open = lerpf(p0.open, 0.9f, smooth(phase(phi, 0.f, 0.15f))) * (1.f - 0.75f * smooth(phase(phi, 0.33f, 0.43f)));
            const float u = phase(phi, 0.45f, 0.85f);
            if (u > 0.f && phi < 0.85f && part != NoPart) {
                const P off = P(2.5f * std::sin(2.f * kPi * 3.f * u), 1.6f * std::sin(2.f * kPi * 2.f * u + 0.5f)) * std::sin(kPi * u);
                f.jigglePart = part;
                f.jiggleIndex = k;
                f.jiggle = off;
                p.g = target + carAff(f).linear(off);
            }
            if (phi >= 0.85f) {
                const float r = smooth(phase(phi, 0.85f, 1.f));
                if (f.w.held == NoPart)
                    p.open = lerpf(0.25f, 0.6f, r);
                p.lift = 0.4f * r;
                p.g = target - reachDir(target) * (8.f * r);
            }
            f.pose = p;
            return f;
        }
        default: { // idle, unknown labels, unlabelled frames: rest near home with a small sway
            const P sway(2.f * std::sin(2.f * kPi * t / 131.f + 0.7f), 1.5f * std::sin(2.f * kPi * t / 97.f));
            const float dist = norm2(home - p0.g);
            const float u = phase(phi, 0.f, dist > 20.f ? 0.55f : 0.3f);
            Pose p = travel(p0, home + sway, u, 0.55f);
            p.open = (f.w.held != NoPart || f.w.tool) ? 0.f : lerpf(p0.open, 0.6f, smooth(u));
            f.pose = p;
            return f;
        }
        }
    }

    // --- drawing -------------------------------------------------------------------------------
    void drawPart(const Canvas &c, int part, float morph, float spin, bool tight) const
    {
        const Color metalEdge = shade(pal.metal, 0.45f);
        switch (part) {
        case Chassis: {
            const Color e = shade(pal.chassis, 0.55f);
            c.roundRect(-48.f, -22.f, 48.f, 22.f, 5.f, pal.chassis, &e);
            c.roundRect(-44.f, -18.f, 44.f, 18.f, 4.f, shade(pal.chassis, 1.12f));
            c.rect(-14.f, -10.f, 14.f, 10.f, shade(pal.chassis, 0.62f)); // battery bay
            for (const P &b : kBoltPos)
                c.circle(b, 2.3f, shade(pal.chassis, 0.4f));
            for (const P &w : kWheelPos) // axle mounts
                c.rect(w.x - 4.f, w.y > 0 ? 17.f : -22.f, w.x + 4.f, w.y > 0 ? 22.f : -17.f, shade(pal.chassis, 0.7f));
            break;
        }
        case Axle:
            c.stadium({-31.f, 0.f}, {31.f, 0.f}, 4.f, pal.metal, &metalEdge);
            c.circle({-31.f, 0.f}, 2.6f, shade(pal.metal, 0.8f));
            c.circle({31.f, 0.f}, 2.6f, shade(pal.metal, 0.8f));
            break;
        case Wheel: {
            const float ax = lerpf(10.f, 11.f, morph), ay = lerpf(10.f, 5.5f, morph);
            c.ellipse({0.f, 0.f}, ax, ay, 0.f, pal.rubber, &kDark);
            c.ellipse({0.f, 0.f}, ax * 0.72f, ay * 0.72f, 0.f, shade(pal.rubber, 1.5f));
            c.ellipse({0.f, 0.f}, ax * 0.42f, ay * 0.42f, 0.f, pal.metal, &metalEdge);
            if (morph < 0.5f)
                c.circle({0.f, 0.f}, 1.2f, kDark);
            break;
        }
        case Bolt: {
            std::array<P, 6> hex;
            for (int i = 0; i < 6; ++i)
                hex[std::size_t(i)] = rotp({3.8f, 0.f}, kPi / 3.f * float(i) + spin);
            if (morph < 0.5f) // lying in the tray or carried: the threaded shank shows
                c.rect(2.f, -1.4f, 11.f, 1.4f, shade(pal.bolt, 0.8f), &metalEdge);
            const Color fill = tight ? pal.boltTight : pal.bolt;
            const Color edge = shade(fill, 0.5f);
            c.convex(hex.data(), 6, fill, &edge);
            const P s = rotp({2.6f, 0.f}, spin + 0.4f);
            c.line(-s, s, kDark);
            if (tight) {
                const P s2 = rotp(s, kPi * 0.5f);
                c.line(-s2, s2, kDark);
            }
            break;
        }
        case Screwdriver: {
            const Color he = shade(pal.handle, 0.5f);
            c.rect(-1.3f, 12.f, 1.3f, kScrewdriverTip - 3.f, pal.metal, &metalEdge);
            c.rect(-0.8f, kScrewdriverTip - 3.f, 0.8f, kScrewdriverTip, shade(pal.metal, 0.6f));
            c.stadium({0.f, -12.f}, {0.f, 12.f}, 9.f, pal.handle, &he);
            for (int i = 0; i < 3; ++i) { // grip ridges roll as the tool turns
                const float x = 3.6f * std::sin(spin + float(i) * 2.094f);
                c.line({x, -9.f}, {x, 9.f}, shade(pal.handle, 0.55f));
            }
            c.rect(-3.f, 9.f, 3.f, 13.f, Color(40, 200, 240)); // ferrule band
            break;
        }
        case Battery: {
            const Color e = shade(pal.battery, 0.5f);
            c.roundRect(-12.f, -7.f, 12.f, 7.f, 2.f, pal.battery, &e);
            c.rect(5.f, -7.f, 12.f, 7.f, shade(pal.battery, 0.6f));
            c.rect(12.f, -3.f, 14.5f, 3.f, Color(80, 150, 200));
            c.rect(-9.f, -1.5f, 2.f, 1.5f, shade(pal.battery, 1.35f));
            break;
        }
        case Body: {
            const Color e = shade(pal.body, 0.5f);
            c.roundRect(-46.f, -21.f, 46.f, 21.f, 9.f, pal.body, &e);
            c.roundRect(18.f, -17.f, 42.f, 17.f, 7.f, shade(pal.body, 1.08f)); // hood
            const Color ge = shade(pal.glass, 0.6f);
            c.roundRect(-22.f, -16.f, 14.f, 16.f, 6.f, pal.glass, &ge);
            c.roundRect(-17.f, -13.f, 7.f, 13.f, 4.f, shade(pal.body, 1.15f)); // roof
            c.circle({43.f, -14.f}, 2.6f, Color(190, 245, 255));
            c.circle({43.f, 14.f}, 2.6f, Color(190, 245, 255));
            c.rect(-46.f, -16.f, -44.f, -10.f, Color(40, 40, 210));
            c.rect(-46.f, 10.f, -44.f, 16.f, Color(40, 40, 210));
            c.line({-40.f, -19.f}, {40.f, -19.f}, shade(pal.body, 0.7f));
            c.line({-40.f, 19.f}, {40.f, 19.f}, shade(pal.body, 0.7f));
            break;
        }
        case Clip: {
            const Color e = shade(pal.clip, 0.5f);
            c.rect(-4.5f, -2.5f, 4.5f, 2.5f, pal.clip, &e);
            c.line({-2.5f, 0.f}, {2.5f, 0.f}, shade(pal.clip, 0.6f));
            break;
        }
        default:
            break;
        }
    }

    // Part-local extents across the grasp (the finger gap when holding it).
    static float gripWidth(int part)
    {
        switch (part) {
        case Chassis: return 24.f;
        case Axle: return 5.f;
        case Wheel: return 18.f;
        case Bolt: return 7.5f;
        case Screwdriver: return 9.f;
        case Battery: return 14.f;
        case Body: return 24.f;
        case Clip: return 5.f;
        default: return 2.f;
        }
    }

    void drawTable(const Canvas &c) const
    {
        c.rect(-600.f, 0.f, 1000.f, 800.f, pal.table);
        if (robot()) { // an anti-static mat with a grid
            const Color lineC = pal.tableLine;
            for (float x = -120.f; x <= 560.f; x += 20.f)
                c.line({x, 0.f}, {x, 480.f}, lineC);
            for (float y = 20.f; y <= 480.f; y += 20.f)
                c.line({-120.f, y}, {560.f, y}, lineC);
        } else { // wooden planks
            for (const auto &g : grain)
                c.polyline(g.data(), int(g.size()), pal.tableLine);
            for (float y = 70.f; y <= 480.f; y += 70.f)
                c.line({-300.f, y}, {800.f, y}, shade(pal.table, 0.6f));
        }
        c.rect(-600.f, -4.f, 1000.f, 2.f, shade(pal.table, 1.25f)); // table edge
        c.rect(-600.f, -7.f, 1000.f, -4.f, shade(pal.table, 0.55f));
    }

    void drawTray(const Canvas &world, const Frame &f) const
    {
        const Canvas c = world.with(trayAff());
        {
            const P sh[4] = {{6.f, 8.f}, {166.f, 8.f}, {166.f, 204.f}, {6.f, 204.f}};
            c.shadow(sh, 4, 0.35f);
        }
        const Color rimEdge = shade(pal.trayRim, 0.55f);
        c.roundRect(0.f, 0.f, 160.f, 196.f, 8.f, pal.trayRim, &rimEdge);
        c.roundRect(5.f, 5.f, 155.f, 191.f, 6.f, pal.trayFloor);
        c.line({118.f, 8.f}, {118.f, 188.f}, shade(pal.trayFloor, 0.8f));
        c.line({8.f, 110.f}, {115.f, 110.f}, shade(pal.trayFloor, 0.8f));
        c.line({8.f, 150.f}, {152.f, 150.f}, shade(pal.trayFloor, 0.8f));
        // Recesses: visible when the slot is empty.
        const Color r = pal.trayRecess;
        const auto at = [&](int part, int k) { return c.with(Aff::place(traySlotLocal(part, k), traySlotAngle(part))); };
        at(Chassis, 0).roundRect(-50.f, -24.f, 50.f, 24.f, 6.f, r);
        at(Body, 0).roundRect(-48.f, -23.f, 48.f, 23.f, 10.f, r);
        at(Screwdriver, 0).stadium({0.f, -15.f}, {0.f, kScrewdriverTip + 1.f}, 12.f, r);
        at(Battery, 0).roundRect(-14.f, -9.f, 16.f, 9.f, 3.f, r);
        for (int k = 0; k < 2; ++k)
            at(Axle, k).stadium({-33.f, 0.f}, {33.f, 0.f}, 7.f, r);
        for (int k = 0; k < 4; ++k) {
            at(Wheel, k).circle({0.f, 0.f}, 12.f, r);
            at(Bolt, k).circle({0.f, 0.f}, 6.f, r);
            at(Clip, k).rect(-6.f, -4.f, 6.f, 4.f, r);
        }
        // The parts still there.
        for (int part = 0; part < PartCount; ++part) {
            const int n = trayCount(f.w, part);
            for (int k = kCapacity[part] - n; k < kCapacity[part]; ++k)
                drawPart(at(part, k), part, 0.f, 0.f, false);
        }
    }

    void drawCar(const Canvas &world, const Frame &f) const
    {
        const World &w = f.w;
        const Aff car = carAff(f);
        const Canvas c = world.with(car);
        const auto jig = [&](int part, int k) { return f.jigglePart == part && f.jiggleIndex == k ? f.jiggle : P(0.f, 0.f); };
        const auto at = [&](int part, int k) {
            return c.with(Aff::place(carLocal(part, k) + jig(part, k), carLocalAngle(part)));
        };
        const bool any = w.placed[Chassis] + w.placed[Axle] + w.placed[Wheel] + w.placed[Body] > 0;
        if (any) {
            // The shadow moves away while the car is lifted during a flip.
            const Canvas s = world.with(Aff::translate(P(5.f, 6.f) * (1.f + 2.5f * f.carLift)) * car);
            const float ext = w.placed[Wheel] > 0 ? 37.f : (w.placed[Axle] > 0 ? 33.f : 23.f);
            const P sh[4] = {{-48.f, -ext}, {48.f, -ext}, {48.f, ext}, {-48.f, ext}};
            s.shadow(sh, 4, 0.3f - 0.12f * f.carLift);
        }
        if (w.placed[Chassis] > 0)
            drawPart(at(Chassis, 0), Chassis, 1.f, 0.f, false);
        for (int k = 0; k < std::min(w.placed[Axle], 2); ++k)
            drawPart(at(Axle, k), Axle, 1.f, 0.f, false);
        for (int k = 0; k < std::min(w.placed[Wheel], 4); ++k)
            drawPart(at(Wheel, k), Wheel, 1.f, 0.f, false);
        const bool bodyOn = w.placed[Body] > 0;
        if (!bodyOn) {
            for (int k = 0; k < std::min(w.placed[Bolt], 4); ++k) {
                const bool tight = k < w.screwed;
                const bool turning = f.screwing && k == std::min(w.screwed, 3);
                drawPart(at(Bolt, k), Bolt, 1.f, turning ? f.spin : 0.f, tight);
            }
            if (w.placed[Battery] > 0)
                drawPart(at(Battery, 0), Battery, 1.f, 0.f, false);
            if (w.placed[Chassis] > 0) { // the battery-bay lid, hinged at y = -9
                const float ce = std::cos(kPi * f.cover);
                const float yEdge = -9.f - 18.f * ce;
                const Color lid = ce > 0.f ? shade(pal.chassis, 1.45f) : shade(pal.chassis, 0.95f);
                const Color e = shade(pal.chassis, 0.45f);
                const Canvas lc = c.with(Aff::translate(jig(Chassis, 0)));
                lc.rect(-14.f, std::min(-9.f, yEdge), 14.f, std::max(-9.f, yEdge), lid, &e);
                if (f.cover > 0.99f)
                    lc.circle({0.f, 6.f}, 1.6f, shade(pal.chassis, 0.45f));
            }
        }
        if (bodyOn)
            drawPart(at(Body, 0), Body, 1.f, 0.f, false);
        for (int k = 0; k < std::min(w.placed[Clip], 4); ++k)
            drawPart(at(Clip, k), Clip, 1.f, 0.f, false);
    }

    void drawHeld(const Canvas &world, const Frame &f, float s) const
    {
        const Pose &p = f.pose;
        if (f.w.tool) {
            // The tool in the fingers, tip pointing away from the base; beside a carried part.
            const P u = reachDir(p.g);
            const float ang = std::atan2(u.y, u.x) - kPi * 0.5f;
            P at = p.g;
            if (f.w.held != NoPart)
                at += P(-u.y, u.x) * (16.f * s) - u * (10.f * s);
            drawPart(world.with(Aff::place(at, ang, s)), Screwdriver, 0.f, f.spin, false);
        }
        if (f.w.held != NoPart)
            drawPart(world.with(Aff::place(p.g, p.rot, s)), f.w.held, p.morph, 0.f, false);
    }

    void drawGripper(const Canvas &c, const Frame &f) const
    {
        const Pose &p = f.pose;
        const float s = 1.f + 0.22f * p.lift;
        const P u = reachDir(p.g), v(-u.y, u.x);
        const P g = p.g;
        const P wrist = g - u * (30.f * s);
        const Color metalE = shade(pal.gripper, 0.45f);
        const Color darkE = shade(pal.gripperDark, 0.5f);
        c.stadium(base, wrist - u * (6.f * s), 20.f * s, shade(pal.gripper, 0.85f), &metalE); // arm link
        c.line(base + v * (5.f * s), wrist + v * (5.f * s) - u * (8.f * s), shade(pal.gripper, 1.15f));
        c.circle(wrist, 12.f * s, pal.gripperDark, &darkE); // wrist joint with the camera
        c.circle(wrist + v * (6.f * s), 3.f * s, Color(40, 30, 25));
        c.circle(wrist + v * (6.f * s), 1.4f * s, Color(120, 80, 60));
        const Canvas hc = c.with(Aff::place(g, std::atan2(-u.x, u.y), 1.f)); // y along u, x across
        hc.rect(-17.f * s, -22.f * s, 17.f * s, -13.f * s, pal.gripper, &metalE); // palm
        drawHeld(c, f, s);
        const int holding = f.w.held != NoPart ? f.w.held : (f.w.tool ? int(Screwdriver) : NoPart);
        const float closed = gripWidth(holding) * 0.5f + 2.5f;
        const float half = lerpf(closed, 15.f, p.open) * s;
        for (int side = -1; side <= 1; side += 2) {
            const float x = float(side) * half;
            const float w = 4.5f * s;
            const float x0 = side < 0 ? x - w : x, x1 = side < 0 ? x : x + w;
            hc.rect(x0, -14.f * s, x1, 5.f * s, shade(pal.gripper, 1.1f), &metalE);
            hc.rect(side < 0 ? x - 1.6f * s : x, -4.f * s, side < 0 ? x : x + 1.6f * s, 4.f * s, pal.rubber);
        }
    }

    void drawHand(const Canvas &c, const Frame &f) const
    {
        const Pose &p = f.pose;
        const float s = 1.f + 0.22f * p.lift;
        const float hs = 1.35f * s; // a hand is large next to the toy's parts
        const P u = reachDir(p.g);
        const P g = p.g;
        const Color skinE = shade(pal.skin, 0.6f);
        const P wrist = g - u * (34.f * hs);
        const Color sleeveE = shade(pal.sleeve, 0.6f);
        c.stadium(base, wrist, 21.f * hs, pal.skin, &skinE); // forearm
        c.stadium(base, lerpp(base, wrist, 0.6f), 27.f * hs, pal.sleeve, &sleeveE);
        c.line(lerpp(base, wrist, 0.2f), lerpp(base, wrist, 0.55f), shade(pal.sleeve, 0.75f)); // a crease
        const Canvas hc = c.with(Aff::place(g, std::atan2(-u.x, u.y), hs)); // y along u, x across
        hc.ellipse({0.f, -19.f}, 12.f, 14.f, 0.f, pal.skin, &skinE); // palm
        hc.ellipse({-1.f, -21.f}, 6.f, 7.f, 0.f, shade(pal.skin, 0.93f)); // the hollow of the palm
        drawHeld(c, f, s);
        const bool holding = f.w.held != NoPart || f.w.tool;
        const float open = holding ? 0.f : p.open;
        const float lengths[4] = {14.f, 16.f, 15.f, 12.f};
        for (int i = 0; i < 4; ++i) {
            const float x = -7.5f + 5.f * float(i);
            const P root(x, -9.f);
            const float spread = (float(i) - 1.5f) * 0.12f * open;
            const float L = lengths[i] * lerpf(0.62f, 1.f, open);
            const P tip = root + rotp({0.f, L}, -spread);
            hc.stadium(root, tip, 4.8f, shade(pal.skin, 1.04f), &skinE);
            hc.circle(tip - P(0.f, 1.8f), 1.2f, shade(pal.skin, 1.2f)); // nail
        }
        // Thumb: swings from the side towards the grasp point as the hand closes.
        const P troot(-12.f, -18.f);
        const P ttip = lerpp(P(-5.f, -3.f), P(-20.f, -4.f), open);
        hc.stadium(troot, ttip, 6.f, shade(pal.skin, 0.97f), &skinE);
    }

    void drawEffectorShadow(const Canvas &c, const Frame &f) const
    {
        const Pose &p = f.pose;
        const P off = P(5.f, 7.f) * (1.f + 3.f * p.lift);
        const P u = reachDir(p.g);
        const float ang = std::atan2(u.y, u.x);
        c.shadowEllipse(p.g - u * 14.f + off, 24.f, 15.f + 3.f * p.lift, ang, 0.32f - 0.14f * p.lift);
    }

    Aff viewAff(const Frame &f, P effector, float t) const
    {
        const float fit = std::min(float(spec.width) / 320.f, float(spec.height) / 240.f);
        P center = viewBase + (effector - viewBase) * viewFollow;
        center += (carCenter - center) * f.focus;
        const float zoom = viewZoom * (1.f + f.zoom) * fit;
        const P shake(0.3f * smoothNoise(spec.seed, 21, t, 19.f), 0.3f * smoothNoise(spec.seed, 22, t, 23.f));
        const float rot = viewRot + (robot() && spec.view != SceneView::Single ? 0.04f * (effector.x - viewBase.x) / 100.f : 0.f)
                          + 0.002f * smoothNoise(spec.seed, 23, t, 41.f);
        const P imgC(float(spec.width) * 0.5f, float(spec.height) * 0.5f);
        return Aff::translate(imgC + shake * fit) * Aff::scale(zoom, zoom * viewSquash) * Aff::rotate(rot) * Aff::translate(-center);
    }

    // `effector` is the grasp point without the tremor (the camera follows it).
    void draw(const Frame &f, P effector, float t, cv::Mat &img) const
    {
        img.setTo(tintColor(pal.wall));
        const Canvas world(img, viewAff(f, effector, t), tint);
        drawTable(world);
        drawTray(world, f);
        drawCar(world, f);
        drawEffectorShadow(world, f);
        if (robot())
            drawGripper(world, f);
        else
            drawHand(world, f);
        cv::subtract(img, vignette, img);
    }

    cv::Scalar tintColor(const Color &c) const { return {c[0] * tint[0], c[1] * tint[1], c[2] * tint[2]}; }

    // --- construction --------------------------------------------------------------------------
    void setUp(std::uint64_t seed)
    {
        std::mt19937_64 rng(mix64(seed ^ 0x5ce7e5ce7eULL));
        std::uniform_real_distribution<float> uni(-1.f, 1.f);
        const auto jit = [&](float a) { return a * uni(rng); };

        trayOrigin = P(12.f + jit(8.f), 42.f + jit(6.f));
        trayAngle = jit(0.035f);
        carCenter = P(305.f + jit(10.f), 145.f + jit(8.f));
        carAngle = jit(0.08f);
        home = P(228.f + jit(8.f), 72.f + jit(6.f));
        base = robot() ? P(232.f + jit(12.f), -95.f) : P(330.f + jit(20.f), 420.f);

        const Color bodies[6] = {{40, 40, 205}, {185, 110, 35}, {35, 190, 230}, {30, 125, 240}, {70, 165, 60}, {215, 215, 220}};
        const Color chassis[3] = {{70, 70, 76}, {95, 80, 60}, {50, 60, 50}};
        const Color skins[4] = {{150, 180, 225}, {125, 160, 210}, {100, 135, 185}, {75, 100, 145}};
        const Color sleeves[4] = {{130, 85, 45}, {70, 70, 75}, {60, 110, 60}, {150, 150, 155}};
        std::uniform_int_distribution<int> pick6(0, 5), pick3(0, 2), pick4(0, 3);
        pal.body = bodies[pick6(rng)];
        pal.chassis = chassis[pick3(rng)];
        pal.skin = skins[pick4(rng)];
        pal.sleeve = sleeves[pick4(rng)];
        pal.glass = Color(95, 70, 50);
        pal.metal = Color(185, 185, 190);
        pal.rubber = Color(38, 38, 42);
        pal.bolt = Color(200, 205, 210);
        pal.boltTight = Color(70, 120, 160); // a darker, brassy head once tightened
        pal.handle = Color(45, 45, 200);
        pal.battery = Color(175, 95, 35);
        pal.clip = Color(30, 185, 250);
        pal.gripper = Color(170, 172, 178);
        pal.gripperDark = Color(72, 72, 78);
        const float tableJ = 1.f + jit(0.06f);
        if (robot()) {
            pal.wall = Color(58, 50, 46);
            pal.table = shade(Color(112, 104, 92), tableJ);
            pal.tableLine = shade(pal.table, 1.12f);
            pal.trayRim = Color(205, 208, 212);
            pal.trayFloor = Color(182, 186, 190);
        } else {
            pal.wall = Color(175, 195, 210);
            pal.table = shade(Color(72, 118, 165), tableJ);
            pal.tableLine = shade(pal.table, 0.85f);
            pal.trayRim = Color(120, 165, 115);
            pal.trayFloor = Color(100, 145, 95);
            // Wood grain: gently wavy lines along the planks.
            for (int i = 0; i < 18; ++i) {
                const float y0 = 8.f + 26.f * float(i) + jit(8.f);
                const float amp = 1.5f + 1.5f * std::fabs(uni(rng));
                const float ph = jit(kPi);
                std::vector<P> line;
                for (int k = 0; k <= 16; ++k) {
                    const float x = -120.f + 45.f * float(k);
                    line.push_back({x, y0 + amp * std::sin(ph + 0.02f * x)});
                }
                grain.push_back(std::move(line));
            }
        }
        pal.trayRecess = shade(pal.trayFloor, 0.82f);

        // Lighting: brightness from the seed, a tint per view.
        const float bright = 1.f + jit(0.07f);
        cv::Vec3f viewTint(1.f, 1.f, 1.f);
        switch (spec.view) {
        case SceneView::Left:
            viewTint = cv::Vec3f(0.93f, 1.f, 1.07f); // warm (BGR)
            viewBase = P(150.f, 140.f);
            viewZoom = 1.25f;
            viewRot = -0.10f;
            viewFollow = 0.35f;
            viewSquash = 1.f;
            break;
        case SceneView::Right:
            viewTint = cv::Vec3f(1.08f, 1.f, 0.93f); // cool
            viewBase = P(292.f, 148.f);
            viewZoom = 1.4f;
            viewRot = 0.12f;
            viewFollow = 0.3f;
            viewSquash = 0.94f;
            break;
        case SceneView::Single:
            viewTint = cv::Vec3f(0.97f, 1.f, 1.03f);
            viewBase = P(200.f, 130.f);
            viewZoom = 0.8f;
            viewRot = 0.f;
            viewFollow = 0.12f;
            viewSquash = 0.9f;
            break;
        }
        viewBase += P(jit(5.f), jit(5.f));
        viewRot += jit(0.02f);
        tint = viewTint * bright;

        // Vignette: darkening grows away from a light centre offset by the seed.
        const int W = std::max(spec.width, 1), H = std::max(spec.height, 1);
        vignette.create(H, W, CV_8UC3);
        const P light(float(W) * (0.5f + jit(0.25f)), float(H) * (0.45f + jit(0.2f)));
        const float strength = 55.f + jit(15.f);
        const float diag2 = float(W) * float(W) + float(H) * float(H);
        for (int y = 0; y < H; ++y) {
            auto *row = vignette.ptr<cv::Vec3b>(y);
            for (int x = 0; x < W; ++x) {
                const float dx = float(x) - light.x, dy = float(y) - light.y;
                const float d2 = (dx * dx + dy * dy) / (0.25f * diag2);
                const auto v = uchar(std::clamp(strength * d2 * d2 * 0.5f + 3.f * d2, 0.f, 120.f));
                row[x] = cv::Vec3b(v, v, v);
            }
        }
    }

    void walk(const Vocabulary &vocabulary)
    {
        std::vector<Act> actOfId(std::size_t(std::max(vocabulary.size(), 0)), Act::Unknown);
        for (int id = 0; id < vocabulary.size(); ++id) {
            const QString name = vocabulary.name(id);
            for (int a = 0; a < int(Act::Unknown); ++a)
                if (name == QLatin1String(kActNames[a]))
                    actOfId[std::size_t(id)] = Act(a);
        }
        if (segments.empty())
            segments.push_back({0, 1, kUnlabelled});
        World w;
        Pose p;
        p.g = home;
        p.open = 0.6f;
        p.lift = 0.55f;
        for (std::size_t i = 0; i < segments.size(); ++i) {
            const int label = segments[i].label;
            acts.push_back(label >= 0 && label < int(actOfId.size()) ? actOfId[std::size_t(label)] : Act::Unknown);
            startWorld.push_back(w);
            startPose.push_back(p);
            const Frame end = evaluate(int(i), 1.f, float(segments[i].end));
            w = end.w;
            p = end.pose;
        }
    }
};

SceneRenderer::SceneRenderer(const Vocabulary &vocabulary, FrameLabels demoLabels, SceneSpec spec)
    : m_impl(std::make_unique<Impl>())
{
    spec.width = std::max(spec.width, 16);
    spec.height = std::max(spec.height, 16);
    m_impl->spec = spec;
    m_impl->frames = int(demoLabels.size());
    m_impl->segments = segmentsFromLabels(demoLabels);
    m_impl->setUp(spec.seed);
    m_impl->walk(vocabulary);
}

SceneRenderer::~SceneRenderer() = default;

int SceneRenderer::frameCount() const { return m_impl->frames; }

void SceneRenderer::render(int t, cv::Mat &bgr) const
{
    const Impl &d = *m_impl;
    bgr.create(d.spec.height, d.spec.width, CV_8UC3);
    t = std::clamp(t, 0, std::max(d.frames - 1, 0));
    // The segment holding t (segments tile the timeline in order).
    const auto it = std::upper_bound(d.segments.begin(), d.segments.end(), t,
                                     [](int frame, const Segment &s) { return frame < s.start; });
    const int si = std::max(int(it - d.segments.begin()) - 1, 0);
    const Segment &seg = d.segments[std::size_t(si)];
    const float phi = clamp01(float(t - seg.start) / float(std::max(seg.length(), 1)));
    Frame f = d.evaluate(si, phi, float(t));
    const P effector = f.pose.g;
    // Small deterministic tremor of the effector.
    f.pose.g += P(0.6f * smoothNoise(d.spec.seed, 1, float(t), 6.f), 0.6f * smoothNoise(d.spec.seed, 2, float(t), 7.f));
    d.draw(f, effector, float(t), bgr);
}

} // namespace xtas
