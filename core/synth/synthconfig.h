#pragma once
// The knobs of the synthetic cross-embodiment dataset (docs/synthetic-data.md explains each and
// how it moves the difficulty). Defaults give the paper's shape: 22 actions, 192-d features,
// 51 + 10 hand videos, 40 robot demonstrations of two views split 16 / 10 / 8 / 6, and a domain gap
// that hand pretraining narrows but zero-shot use does not cross. The defaults before the gap model
// (docs/synthetic-data.md): sharedSignal 0, domainRotation 0.9, robotNoise 1.5.

#include <QJsonObject>

#include <cstdint>

namespace xtas {

struct SynthConfig {
    std::uint64_t seed = 42;

    // Sizes.
    int handTrain = 51;
    int handVal = 10;
    int robotTrain = 16; // demonstrations (x2 streams)
    int robotVal = 10;
    int robotTest = 8;
    int robotCal = 6;
    int featureDim = 192;

    // Timing: frames per second of every stream, and duration scales (robot teleoperation is
    // slower than a human hand).
    int fps = 15;
    double lengthScale = 1.0;      // multiplies every segment duration (sample: shorter videos)
    double robotSlowdown = 1.4;
    double durationShape = 9.0;    // gamma shape of segment durations (coefficient of variation 1/3)

    // Task grammar variation.
    double idleBetweenSteps = 0.25;
    double mistakeRate = 0.25;     // probability that a demonstration contains a mistake

    // Features: prototype structure, the domain gap, and noise.
    int signalDims = 12;           // class information lives in a subspace of this many dimensions
    double verbWeight = 0.55;      // share of a class prototype from its verb (pick, insert, ...)
    double objectWeight = 0.55;    // ... from its object (wheel, bolt, ...): related actions look alike
    double motionWeight = 0.6;     // drift along a per-class direction as the action progresses
    double transitionFrames = 5;   // soft blend between neighbouring actions
    double domainRotation = 1.0;   // 0: robot features = hand features; 1: a random rotation
    double sharedSignal = 0.4;     // share of the signal dimensions both embodiments see alike (the parts,
                                   // the car); the rest (the hand or gripper) goes through domainRotation
    double domainOffset = 0.35;    // norm of the robot's constant feature offset
    double handNoise = 1.0;        // noise std per dimension; prototypes have unit std per signal dimension
    double robotNoise = 3.0;
    double noiseCorrelation = 0.9; // AR(1) coefficient of the temporally correlated noise
    double viewOcclusion = 0.45;   // how much a wrist view dims the actions it sees poorly
    double viewRotation = 0.25;    // how differently the two views see the same action

    // Videos.
    bool videos = true;
    int videoWidth = 320;
    int videoHeight = 240;
    int maxRightOffset = 4;        // the right camera starts up to this many frames after the left

    QJsonObject toJson() const;
};

} // namespace xtas
