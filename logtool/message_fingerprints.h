#pragma once
// Which tether message type an encoded message is, from its first eight bytes: the fingerprint
// lcm-gen computes from a type's fields (not its name), big endian, as every encoded LCM message
// begins. A log's events name their channel, not their type; this names the type.

#include <cstdint>
#include <optional>
#include <string>

namespace tether::logtool {

// The fingerprint of an encoded message; nothing when it is shorter than eight bytes.
std::optional<int64_t> fingerprintOf(const uint8_t* data, int64_t size);

// The name of the tether type with this fingerprint ("laser_scan_t", and "laser_scan_f32_t" for
// the float scans of older logs), or an empty string for none of them.
std::string typeNameOf(int64_t fingerprint);

// The name of an encoded message's type as info shows it: a tether type's name, "unknown
// 0x<fingerprint>" for another, "short" for fewer than eight bytes.
std::string describeType(const uint8_t* data, int64_t size);

}  // namespace tether::logtool
