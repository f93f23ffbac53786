#include "synth/synthconfig.h"

#include <QString>

namespace xtas {

QJsonObject SynthConfig::toJson() const
{
    return {{QStringLiteral("seed"), QString::number(seed)},
            {QStringLiteral("hand_train"), handTrain},
            {QStringLiteral("hand_val"), handVal},
            {QStringLiteral("robot_train"), robotTrain},
            {QStringLiteral("robot_val"), robotVal},
            {QStringLiteral("robot_test"), robotTest},
            {QStringLiteral("robot_cal"), robotCal},
            {QStringLiteral("feature_dim"), featureDim},
            {QStringLiteral("fps"), fps},
            {QStringLiteral("length_scale"), lengthScale},
            {QStringLiteral("robot_slowdown"), robotSlowdown},
            {QStringLiteral("duration_shape"), durationShape},
            {QStringLiteral("idle_between_steps"), idleBetweenSteps},
            {QStringLiteral("mistake_rate"), mistakeRate},
            {QStringLiteral("signal_dims"), signalDims},
            {QStringLiteral("verb_weight"), verbWeight},
            {QStringLiteral("object_weight"), objectWeight},
            {QStringLiteral("motion_weight"), motionWeight},
            {QStringLiteral("transition_frames"), transitionFrames},
            {QStringLiteral("domain_rotation"), domainRotation},
            {QStringLiteral("shared_signal"), sharedSignal},
            {QStringLiteral("domain_offset"), domainOffset},
            {QStringLiteral("hand_noise"), handNoise},
            {QStringLiteral("robot_noise"), robotNoise},
            {QStringLiteral("noise_correlation"), noiseCorrelation},
            {QStringLiteral("view_occlusion"), viewOcclusion},
            {QStringLiteral("view_rotation"), viewRotation},
            {QStringLiteral("videos"), videos},
            {QStringLiteral("video_size"), QStringLiteral("%1x%2").arg(videoWidth).arg(videoHeight)},
            {QStringLiteral("max_right_offset"), maxRightOffset}};
}

} // namespace xtas
