#include "relay/channel_types.h"

namespace tether::relay {

const std::vector<std::string>& tetherChannels() {
  namespace ch = common::channels;
  static const std::vector<std::string> all{
      ch::kTruth,        ch::kBaseLaser,  ch::kBaseCamera,  ch::kExplorerCamera, ch::kBaseOdom,
      ch::kExplorerOdom, ch::kBaseCmd,    ch::kExplorerCmd, ch::kCameraRequest,  ch::kTracker,
      ch::kExplorerPose, ch::kCapture,    ch::kPlan,        ch::kStatus,         ch::kVisualFix,
      ch::kFloorMap,     ch::kRelocation, ch::kProperty};
  return all;
}

std::string messageTypeOf(const std::string& channel) {
  return withChannelType(channel, [](const auto& m) { return std::string(m.getTypeName()); });
}

const char* receptionName(Reception r) {
  switch (r) {
    case Reception::kAccepted:
      return "accepted";
    case Reception::kUndecodable:
      return "undecodable";
    case Reception::kInvalid:
      return "invalid";
  }
  return "unknown";
}

Reception receiveOn(const std::string& channel, const uint8_t* data, size_t size,
                    std::string* error) {
  return withChannelType(channel, [&](auto m) {
    if (!common::decodeMessage(data, size, m)) return Reception::kUndecodable;
    if (const auto e = common::validate(m)) {
      if (error) *error = *e;
      return Reception::kInvalid;
    }
    return Reception::kAccepted;
  });
}

}  // namespace tether::relay
