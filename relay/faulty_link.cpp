#include "relay/faulty_link.h"

#include <algorithm>
#include <utility>

namespace tether::relay {

FaultyLink::FaultyLink(const FaultParams& params) : p_(params), rng_(params.seed) {
  validateFaultParams(p_);
  channels_ = std::regex(p_.channels);
}

double FaultyLink::drawDelay() {
  if (p_.delay_ms <= 0.0 && p_.jitter_ms <= 0.0) return 0.0;
  return std::max(0.0, p_.delay_ms + p_.jitter_ms * normal_(rng_)) * 1e-3;
}

void FaultyLink::schedule(Datagram message, double due_s) {
  queue_.push(Pending{due_s, seq_++, std::move(message)});
}

void FaultyLink::releaseHeld(double after_due_s) {
  if (!held_) return;
  // Queued after the message that overtook it: same time or later, later sequence number.
  held_->due_s = std::max(held_->due_s, after_due_s);
  held_->seq = seq_++;
  queue_.push(std::move(*held_));
  held_.reset();
}

void FaultyLink::offer(Datagram message, double now_s) {
  ++counts_.offered;
  ++counts_.offered_by_channel[message.channel];
  if (!std::regex_match(message.channel, channels_)) {
    ++counts_.passed;
    ++counts_.forwarded;
    schedule(std::move(message), now_s);
    return;
  }
  // Every draw is made for every message, so that one fault's setting does not change the
  // others' random sequence.
  const double u_loss = uniform_(rng_), u_dup = uniform_(rng_), u_reorder = uniform_(rng_);
  const double delay = drawDelay();
  if (p_.outage.covers(now_s)) {
    ++counts_.lost_in_outage;
    ++counts_.lost_by_channel[message.channel];
    return;
  }
  if (u_loss < p_.loss) {
    ++counts_.lost;
    ++counts_.lost_by_channel[message.channel];
    return;
  }
  ++counts_.forwarded;
  if (delay > 0.0) ++counts_.delayed;
  counts_.delay_sum_s += delay;
  const double due = now_s + delay;
  const bool duplicate = u_dup < p_.duplicate;
  if (duplicate) ++counts_.duplicated;
  if (held_) {
    ++counts_.reordered;
    const double held_due = held_->due_s;
    // This message goes first, the held one right after it.
    if (duplicate) schedule(message, std::max(due, held_due));
    schedule(duplicate ? message : std::move(message), std::max(due, held_due));
    releaseHeld(std::max(due, held_due));
    return;
  }
  if (duplicate) schedule(message, due);
  if (u_reorder < p_.reorder) {
    held_ = Pending{due, 0, std::move(message)};
    held_since_s_ = now_s;
    return;
  }
  schedule(std::move(message), due);
}

std::vector<Datagram> FaultyLink::takeDue(double now_s) {
  if (held_ && now_s >= held_since_s_ + kMaxHoldS) releaseHeld(now_s);
  std::vector<Datagram> out;
  while (!queue_.empty() && queue_.top().due_s <= now_s) {
    // priority_queue::top is const: the payload is copied once, out of the queue.
    out.push_back(queue_.top().message);
    queue_.pop();
  }
  return out;
}

std::optional<double> FaultyLink::nextDue() const {
  std::optional<double> t;
  if (!queue_.empty()) t = queue_.top().due_s;
  if (held_) {
    const double h = held_since_s_ + kMaxHoldS;
    t = t ? std::min(*t, h) : h;
  }
  return t;
}

}  // namespace tether::relay
