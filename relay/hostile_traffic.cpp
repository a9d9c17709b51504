#include "relay/hostile_traffic.h"

#include <cmath>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace tether::relay {

namespace {

using Rng = std::mt19937_64;

double uniform(Rng& r, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(r);
}
int pick(Rng& r, size_t n) {
  return static_cast<int>(std::uniform_int_distribution<size_t>(0, n - 1)(r));
}
// Simulation time of a session that has run a while (us).
int64_t plausibleUtime(Rng& r) { return std::uniform_int_distribution<int64_t>(2e6, 2e9)(r); }

tether::pose2_t pose(Rng& r) { return {uniform(r, -5, 5), uniform(r, -5, 5), uniform(r, -3, 3)}; }
void cov(Rng& r, double* c) {
  for (int i = 0; i < 9; ++i) c[i] = i % 4 == 0 ? uniform(r, 1e-6, 1e-2) : 0.0;
}

// The plausible message of each type: small (a few hundred bytes), every field in range.
void fill(tether::truth_t& m, Rng& r) {
  m.num_robots = 2;
  m.names = {"base", "explorer"};
  m.poses = {pose(r), pose(r)};
}
void fill(tether::laser_scan_t& m, Rng& r) {
  m.angle_min = -1.5f;
  m.angle_increment = 3.0f / 64;
  m.range_min = 0.1f;
  m.range_max = 20.0f;
  for (int i = 0; i < 64; ++i) m.ranges_mm.push_back(static_cast<int16_t>(uniform(r, 500, 8000)));
  m.num_ranges = 64;
}
void fill(tether::image_t& m, Rng& r) {
  m.request_id = -1;
  m.width = m.height = 8;
  m.encoding = tether::image_t::GRAY8;
  m.fx = m.fy = 10.0;
  m.cx = m.cy = 4.0;
  for (int i = 0; i < 64; ++i) m.data.push_back(static_cast<uint8_t>(r()));
  m.size = 64;
}
void fill(tether::odometry_t& m, Rng& r) {
  m.pose = pose(r);
  m.d_left = m.d_right = uniform(r, 0, 0.01);
  m.v = uniform(r, 0, 0.3);
  m.distance = uniform(r, 0, 50);
}
void fill(tether::velocity_cmd_t& m, Rng& r) {
  m.v = uniform(r, -0.3, 0.3);
  m.omega = uniform(r, -0.5, 0.5);
}
void fill(tether::camera_request_t& m, Rng& r) {
  m.request_id = static_cast<int64_t>(r() % 1000);
  m.camera = r() % 2 ? "base" : "explorer";
  m.action = tether::camera_request_t::CAPTURE;
  m.pan = 0.0;
}
void fill(tether::tracker_t& m, Rng& r) {
  m.method = tether::tracker_t::LASER;
  m.valid = true;
  m.rho = uniform(r, 0.5, 5);
  m.phi = uniform(r, -1, 1);
  m.theta = uniform(r, -3, 3);
  cov(r, m.cov_rpt);
  m.quality = uniform(r, 0.5, 1);
  m.base_pose = pose(r);
  cov(r, m.base_cov);
  m.explorer_pose = pose(r);
  cov(r, m.explorer_cov);
  m.used_beams = {10, 11, 12};
  m.num_used = 3;
}
void fill(tether::pose_estimate_t& m, Rng& r) {
  m.pose = pose(r);
  cov(r, m.cov);
  m.odometry_pose = pose(r);
  m.sources = tether::pose_estimate_t::ODOMETRY;
}
void fill(tether::capture_t& m, Rng& r) {
  m.capture_id = static_cast<int64_t>(r() % 100);
  fill(m.image, r);
  m.image.utime = plausibleUtime(r);
  m.fused_pose = pose(r);
  cov(r, m.fused_cov);
  m.odometry_pose = pose(r);
  m.tracker_pose = pose(r);
  cov(r, m.tracker_cov);
}
void fill(tether::plan_t& m, Rng& r) {
  m.world = "tiny";
  m.spacing = 0.5;
  m.num_legs = 1;
  m.base_stations = {pose(r)};
  tether::waypoint_t w{};
  w.x = uniform(r, -2, 2);
  w.y = uniform(r, -2, 2);
  w.num_headings = 1;
  w.headings = {uniform(r, -3, 3)};
  m.waypoints = {w, w};
  m.waypoints[1].id = 1;
  m.num_waypoints = 2;
}
void fill(tether::status_t& m, Rng& r) {
  m.process = r() % 2 ? "explorer" : "base";
  m.state = "mapping";
  m.detail = "leg=0";
  m.done = 1;
  m.total = 10;
  m.counter_names = {"captures", "lost_events"};
  m.counter_values = {1, 0};
  m.num_counters = 2;
}
void fill(tether::visual_fix_t& m, Rng& r) {
  m.pose = pose(r);
  cov(r, m.cov);
  m.log_likelihood = uniform(r, -100, 0);
  m.landmarks_matched = 5;
}
void fill(tether::occupancy_grid_t& m, Rng& r) {
  m.station_pose = pose(r);
  m.version = 1;
  m.resolution = 0.1;
  m.width = m.height = 8;
  m.num_cells = 64;
  for (int i = 0; i < 64; ++i) m.cells.push_back(static_cast<int8_t>(r() % 2 ? 0 : 100));
}
void fill(tether::relocation_t& m, Rng& r) {
  m.sender = tether::relocation_t::BASE;
  m.state = tether::relocation_t::TRACKING;
  m.station_pose = pose(r);
  m.next_station = tether::relocation_t::NEXT_UNKNOWN;
  m.next_pose = pose(r);
  m.num_next_area = 4;
  m.next_area_x = {0, 1, 1, 0};
  m.next_area_y = {0, 0, 1, 1};
}
void fill(tether::property_reading_t& m, Rng& r) {
  m.name = "radiation_uSv_h";
  m.units = "uSv/h";
  m.value = uniform(r, 0, 5);
  m.sigma = 0.05;
}

// The numbers validation must find absurd (fields a subscriber acts on), by type.
struct Numbers {
  std::vector<double*> d;
  std::vector<float*> f;
  void pose(tether::pose2_t& p) { d.insert(d.end(), {&p.x, &p.y, &p.theta}); }
  void array(double* a, int n) {
    for (int i = 0; i < n; ++i) d.push_back(a + i);
  }
};
void numbers(tether::truth_t& m, Numbers& n) {
  for (auto& p : m.poses) n.pose(p);
}
void numbers(tether::laser_scan_t& m, Numbers& n) {
  // Every millimetre count is a range: only the limits can be absurd.
  n.f.insert(n.f.end(), {&m.angle_min, &m.angle_increment, &m.range_min, &m.range_max});
}
void numbers(tether::image_t& m, Numbers& n) {
  n.d.insert(n.d.end(), {&m.pan, &m.fx, &m.fy, &m.cx, &m.cy});
}
void numbers(tether::odometry_t& m, Numbers& n) {
  n.pose(m.pose);
  n.d.insert(n.d.end(), {&m.d_left, &m.d_right, &m.v, &m.omega, &m.distance});
}
void numbers(tether::velocity_cmd_t& m, Numbers& n) { n.d.insert(n.d.end(), {&m.v, &m.omega}); }
void numbers(tether::camera_request_t& m, Numbers& n) { n.d.push_back(&m.pan); }
void numbers(tether::tracker_t& m, Numbers& n) {
  n.d.insert(n.d.end(), {&m.rho, &m.phi, &m.theta, &m.quality});
  n.array(m.cov_rpt, 9);
  n.pose(m.base_pose);
  n.array(m.base_cov, 9);
  n.pose(m.explorer_pose);
  n.array(m.explorer_cov, 9);
}
void numbers(tether::pose_estimate_t& m, Numbers& n) {
  n.pose(m.pose);
  n.array(m.cov, 9);
  n.pose(m.odometry_pose);
}
void numbers(tether::capture_t& m, Numbers& n) {
  numbers(m.image, n);
  n.pose(m.fused_pose);
  n.array(m.fused_cov, 9);
  n.pose(m.odometry_pose);
  n.pose(m.tracker_pose);
  n.array(m.tracker_cov, 9);
}
void numbers(tether::plan_t& m, Numbers& n) {
  n.d.push_back(&m.spacing);
  for (auto& p : m.base_stations) n.pose(p);
  for (auto& w : m.waypoints) {
    n.d.insert(n.d.end(), {&w.x, &w.y});
    for (auto& h : w.headings) n.d.push_back(&h);
  }
}
void numbers(tether::status_t&, Numbers&) {}
void numbers(tether::visual_fix_t& m, Numbers& n) {
  n.pose(m.pose);
  n.array(m.cov, 9);
}
void numbers(tether::occupancy_grid_t& m, Numbers& n) {
  n.pose(m.station_pose);
  n.d.insert(n.d.end(), {&m.resolution, &m.origin_x, &m.origin_y});
}
void numbers(tether::relocation_t& m, Numbers& n) {
  n.pose(m.station_pose);
  n.pose(m.next_pose);
  for (auto* a : {&m.next_area_x, &m.next_area_y})
    for (auto& x : *a) n.d.push_back(&x);
}
void numbers(tether::property_reading_t& m, Numbers& n) {
  n.d.insert(n.d.end(), {&m.value, &m.sigma});
}

// String fields a 10 MB string can go into.
template <typename Msg>
std::vector<std::string*> strings(Msg&) {
  return {};
}
std::vector<std::string*> strings(tether::truth_t& m) { return {&m.names[0], &m.names[1]}; }
std::vector<std::string*> strings(tether::camera_request_t& m) { return {&m.camera}; }
std::vector<std::string*> strings(tether::tracker_t& m) { return {&m.reason}; }
std::vector<std::string*> strings(tether::plan_t& m) { return {&m.world}; }
std::vector<std::string*> strings(tether::property_reading_t& m) { return {&m.name, &m.units}; }
std::vector<std::string*> strings(tether::status_t& m) {
  return {&m.process, &m.state, &m.detail, &m.counter_names[0]};
}

// Empties the type's last array so that its count is the last 4 bytes of the encoding; false
// for a type that does not end with an array.
template <typename Msg>
bool countLast(Msg&) {
  return false;
}
bool countLast(tether::truth_t& m) {
  m.num_robots = 0;
  m.names.clear();
  m.poses.clear();
  return true;
}
bool countLast(tether::laser_scan_t& m) {
  m.num_ranges = 0;
  m.ranges_mm.clear();
  return true;
}
bool countLast(tether::image_t& m) {
  m.size = 0;
  m.data.clear();
  return true;
}
bool countLast(tether::tracker_t& m) {
  m.num_used = 0;
  m.used_beams.clear();
  return true;
}
bool countLast(tether::status_t& m) {
  m.num_counters = 0;
  m.counter_names.clear();
  m.counter_values.clear();
  return true;
}
bool countLast(tether::occupancy_grid_t& m) {
  m.num_cells = 0;
  m.cells.clear();
  return true;
}
bool countLast(tether::relocation_t& m) {
  m.num_next_area = 0;
  m.next_area_x.clear();
  m.next_area_y.clear();
  return true;
}

template <typename Msg>
std::vector<uint8_t> encoded(const Msg& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  if (m.encode(b.data(), 0, static_cast<int>(b.size())) != static_cast<int>(b.size()))
    throw std::logic_error("hostile traffic: a message did not encode");
  return b;
}

void putBigEndian32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(v >> (24 - 8 * k));
}

template <typename Msg>
Msg plausibleOf(Rng& r) {
  Msg m{};
  m.utime = plausibleUtime(r);
  fill(m, r);
  return m;
}

// An absurd message of type Msg: one value made absurd, named in `out.what`.
template <typename Msg>
void makeAbsurd(Rng& r, double huge_string_share, HostileMessage& out) {
  Msg m = plausibleOf<Msg>(r);
  out.expected = Reception::kInvalid;
  std::vector<std::string*> text = strings(m);
  if (!text.empty() && std::bernoulli_distribution(huge_string_share)(r)) {
    *text[pick(r, text.size())] = std::string(10 << 20, 'x');
    out.what = "string_10mb";
    out.bytes = encoded(m);
    return;
  }
  const int choice = pick(r, 10);
  Msg counted = m;
  if (choice < 2 && countLast(counted)) {
    // The count of the last array, now the last 4 bytes, patched to negative or huge.
    out.bytes = encoded(counted);
    const bool negative = r() % 2;
    const uint32_t count =
        negative ? 0xFFFFFFFFu - static_cast<uint32_t>(pick(r, 1000)) : 0x7FFFFFF0u;
    putBigEndian32(out.bytes, out.bytes.size() - 4, count);
    out.what = negative ? "count_negative" : "count_huge";
    out.expected = Reception::kUndecodable;
    return;
  }
  Numbers n;
  numbers(m, n);
  const size_t slots = n.d.size() + n.f.size();
  if (choice < 5 || slots == 0) {
    static const int64_t times[] = {-1, -(int64_t{1} << 40), int64_t{1} << 62};
    static const char* names[] = {"time_zero", "time_negative", "time_future"};
    const int t = pick(r, 3);
    m.utime = times[t];
    out.what = names[t];
  } else {
    static const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(), 1e308, -1e308};
    static const char* names[] = {"nan", "inf", "-inf", "1e308", "-1e308"};
    const int v = pick(r, 5);
    const size_t slot = static_cast<size_t>(pick(r, slots));
    if (slot < n.d.size()) {
      *n.d[slot] = values[v];
    } else {
      *n.f[slot - n.d.size()] = static_cast<float>(values[v]);  // ±1e308 is ±inf as a float
    }
    out.what = names[v];
  }
  out.bytes = encoded(m);
}

}  // namespace

const char* hostileKindName(HostileKind k) {
  switch (k) {
    case HostileKind::kRandom:
      return "random";
    case HostileKind::kForeign:
      return "foreign";
    case HostileKind::kAbsurd:
      return "absurd";
  }
  return "unknown";
}

std::vector<HostileKind> parseHostileKinds(const std::string& text) {
  std::vector<HostileKind> kinds;
  std::stringstream in(text);
  for (std::string word; std::getline(in, word, ',');) {
    bool known = false;
    for (HostileKind k : {HostileKind::kRandom, HostileKind::kForeign, HostileKind::kAbsurd}) {
      if (word == hostileKindName(k)) {
        kinds.push_back(k);
        known = true;
      }
    }
    if (!known)
      throw std::invalid_argument("kind '" + word + "': expected random, foreign or absurd");
  }
  if (kinds.empty()) throw std::invalid_argument("no kind of hostile message given");
  return kinds;
}

std::vector<std::string> channelsMatching(const std::string& regex) {
  std::regex re;
  try {
    re = std::regex(regex, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument("channel regex '" + regex + "': " + e.what());
  }
  std::vector<std::string> out;
  for (const auto& c : tetherChannels())
    if (std::regex_match(c, re)) out.push_back(c);
  if (out.empty()) throw std::invalid_argument("channel regex '" + regex + "' matches none");
  return out;
}

HostileTraffic::HostileTraffic(HostileParams p) : p_(std::move(p)), rng_(p_.seed) {
  if (p_.channels.empty()) throw std::invalid_argument("hostile traffic: no channel");
  if (p_.kinds.empty()) throw std::invalid_argument("hostile traffic: no kind");
  if (!(p_.huge_string_share >= 0.0 && p_.huge_string_share <= 1.0))
    throw std::invalid_argument("hostile traffic: share of 10 MB strings outside [0, 1]");
  for (const auto& c : p_.channels) messageTypeOf(c);  // throws for a channel not tether's
}

HostileMessage HostileTraffic::next() {
  const std::string& channel = p_.channels[pick(rng_, p_.channels.size())];
  return make(channel, p_.kinds[pick(rng_, p_.kinds.size())]);
}

HostileMessage HostileTraffic::make(const std::string& channel, HostileKind kind) {
  switch (kind) {
    case HostileKind::kRandom:
      return random(channel);
    case HostileKind::kForeign:
      return foreign(channel);
    case HostileKind::kAbsurd:
      return absurd(channel);
  }
  throw std::logic_error("hostile traffic: unknown kind");
}

std::vector<uint8_t> HostileTraffic::plausible(const std::string& channel) {
  return withChannelType(channel, [&](auto m) { return encoded(plausibleOf<decltype(m)>(rng_)); });
}

HostileMessage HostileTraffic::random(const std::string& channel) {
  HostileMessage out{channel, HostileKind::kRandom, "random_bytes", Reception::kUndecodable, {}};
  const bool fingerprinted = rng_() % 2;
  if (fingerprinted) {
    // The type's own fingerprint, then a random body: what once killed a decoder.
    out.what = "fingerprint_random_body";
    out.bytes = withChannelType(channel, [&](auto m) {
      std::vector<uint8_t> b = encoded(decltype(m){});
      b.resize(8);
      return b;
    });
  }
  const size_t body = std::uniform_int_distribution<size_t>(0, fingerprinted ? 512 : 2048)(rng_);
  for (size_t i = 0; i < body; ++i) out.bytes.push_back(static_cast<uint8_t>(rng_()));
  // A random body that happens to decode as the type is not random bytes: one more byte, and
  // decodeMessage (which takes only whole messages) refuses it.
  while (receiveOn(channel, out.bytes.data(), out.bytes.size()) != Reception::kUndecodable)
    out.bytes.push_back(static_cast<uint8_t>(rng_()));
  return out;
}

HostileMessage HostileTraffic::foreign(const std::string& channel) {
  const std::string own = messageTypeOf(channel);
  std::vector<std::string> others;
  for (const auto& c : tetherChannels())
    if (messageTypeOf(c) != own) others.push_back(c);
  const std::string& other = others[pick(rng_, others.size())];
  return {channel, HostileKind::kForeign, "type:" + messageTypeOf(other), Reception::kUndecodable,
          plausible(other)};
}

HostileMessage HostileTraffic::absurd(const std::string& channel) {
  HostileMessage out{channel, HostileKind::kAbsurd, "", Reception::kInvalid, {}};
  withChannelType(channel, [&](auto m) {
    makeAbsurd<decltype(m)>(rng_, p_.huge_string_share, out);
    return 0;
  });
  return out;
}

}  // namespace tether::relay
