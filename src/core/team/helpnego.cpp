// HelpNego (include/harmonic_nav/core/team/helpnego.hpp).
#include "harmonic_nav/core/team/helpnego.hpp"

#include <cmath>
#include <limits>

#include "harmonic_nav/core/error.hpp"

namespace harmonic_nav {
namespace team {

const char* toString(NegoKind k) {
  switch (k) {
    case NegoKind::kInitiate:
      return "initiate";
    case NegoKind::kReply:
      return "reply";
    case NegoKind::kAward:
      return "award";
    case NegoKind::kAccept:
      return "accept";
    case NegoKind::kDecline:
      return "decline";
    case NegoKind::kRelease:
      return "release";
  }
  return "?";
}

const char* toString(NegoRole r) {
  switch (r) {
    case NegoRole::kFree:
      return "free";
    case NegoRole::kInitiator:
      return "initiator";
    case NegoRole::kCandidate:
      return "candidate";
    case NegoRole::kHelper:
      return "helper";
  }
  return "?";
}

void HelpNegoOptions::validate() const {
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError("HelpNegoOptions", std::string("key '") + key + "'",
                       "must be a finite number > 0 [s] (got " + std::to_string(v) + ")");
  };
  positive("reply_window", reply_window);
  positive("resend_period", resend_period);
  positive("accept_timeout", accept_timeout);
  positive("arrive_timeout", arrive_timeout);
  positive("candidate_timeout", candidate_timeout);
  if (!(exclude_time >= 0.0) || !std::isfinite(exclude_time))
    throw InputError("HelpNegoOptions", "key 'exclude_time'",
                     "must be a finite number >= 0 [s] (got " + std::to_string(exclude_time) + ")");
}

HelpNego::HelpNego(int self, HelpNegoOptions options) : self_(self), o_(options) {
  o_.validate();
}

NegoMessage HelpNego::make(NegoKind k, int to) const {
  NegoMessage m;
  m.kind = k;
  m.from = self_;
  m.to = to;
  m.target = target_;
  m.initiator = role_ == NegoRole::kInitiator ? self_ : partner_;
  m.priority = priority_;
  m.x = x_;
  m.y = y_;
  return m;
}

void HelpNego::becomeFree(bool dropped) {
  if (dropped && (role_ == NegoRole::kCandidate || role_ == NegoRole::kHelper)) dropped_ = true;
  role_ = NegoRole::kFree;
  target_ = partner_ = -1;
  accepted_ = false;
  replies_.clear();
}

void HelpNego::restartSession(double now) {
  partner_ = -1;
  accepted_ = false;
  replies_.clear();
  since_ = now;
  last_send_ = -1e9;
}

void HelpNego::initiate(int target, double x, double y, double now, std::int64_t step) {
  if (role_ == NegoRole::kInitiator && target_ == target) return;
  role_ = NegoRole::kInitiator;
  target_ = target;
  x_ = x;
  y_ = y;
  priority_ = step * 4096 + self_;
  excluded_.clear();
  restartSession(now);
}

std::vector<NegoMessage> HelpNego::release(double) {
  std::vector<NegoMessage> out;
  if (role_ == NegoRole::kInitiator && partner_ >= 0)
    out.push_back(make(NegoKind::kRelease, partner_));
  becomeFree(false);
  return out;
}

void HelpNego::partnerLost() {
  becomeFree(false);
}

void HelpNego::lost(int robot, double now) {
  if (robot < 0 || robot == self_ || robot != partner_) return;
  if (role_ == NegoRole::kInitiator) {
    excluded_[robot] = now + o_.exclude_time;
    restartSession(now);
  } else if (role_ == NegoRole::kCandidate || role_ == NegoRole::kHelper) {
    becomeFree(true);
  }
}

bool HelpNego::takeYielded() {
  const bool y = yielded_;
  yielded_ = false;
  return y;
}

bool HelpNego::takeDropped() {
  const bool d = dropped_;
  dropped_ = false;
  return d;
}

std::vector<NegoMessage> HelpNego::receive(const NegoMessage& m, double now, bool free,
                                           const CostFn& cost) {
  std::vector<NegoMessage> out;
  if (m.from == self_ || (m.to >= 0 && m.to != self_)) return out;
  switch (m.kind) {
    case NegoKind::kInitiate: {
      // A prior session while ours has nobody: yield to it.
      if (role_ == NegoRole::kInitiator && m.target != target_ && m.priority < priority_ &&
          replies_.empty() && partner_ < 0) {
        becomeFree(false);
        yielded_ = true;
        free = true;
      }
      if (role_ == NegoRole::kFree && free) {
        const double c = cost(m);
        if (!std::isfinite(c)) return out;
        role_ = NegoRole::kCandidate;
        target_ = m.target;
        x_ = m.x;
        y_ = m.y;
        partner_ = m.from;
        priority_ = m.priority;
        since_ = now;
        NegoMessage r = make(NegoKind::kReply, m.from);
        r.cost = c;
        out.push_back(r);
      } else if (role_ == NegoRole::kCandidate && partner_ == m.from && target_ == m.target) {
        NegoMessage r = make(NegoKind::kReply, m.from);  // our reply may have been lost
        r.cost = cost(m);
        if (std::isfinite(r.cost)) out.push_back(r);
      }
      return out;
    }
    case NegoKind::kReply:
      if (role_ == NegoRole::kInitiator && m.target == target_ && partner_ < 0) {
        const auto ex = excluded_.find(m.from);
        if (ex == excluded_.end() || ex->second <= now) replies_[m.from] = m.cost;
      }
      return out;
    case NegoKind::kAward:
      if ((role_ == NegoRole::kCandidate || role_ == NegoRole::kHelper) && partner_ == m.from &&
          target_ == m.target) {
        role_ = NegoRole::kHelper;
        since_ = now;
        out.push_back(make(NegoKind::kAccept, m.from));
      } else {
        NegoMessage d;
        d.kind = NegoKind::kDecline;
        d.from = self_;
        d.to = m.from;
        d.target = m.target;
        d.initiator = m.from;
        out.push_back(d);
      }
      return out;
    case NegoKind::kAccept:
      if (role_ == NegoRole::kInitiator && m.target == target_ && m.from == partner_)
        accepted_ = true;
      return out;
    case NegoKind::kDecline:
      if (role_ == NegoRole::kInitiator && m.target == target_ && m.from == partner_) {
        excluded_[m.from] = now + o_.exclude_time;
        restartSession(now);
      }
      return out;
    case NegoKind::kRelease:
      if ((role_ == NegoRole::kCandidate || role_ == NegoRole::kHelper) && m.from == partner_)
        becomeFree(true);
      return out;
  }
  return out;
}

std::vector<NegoMessage> HelpNego::tick(double now) {
  std::vector<NegoMessage> out;
  const bool resend = now - last_send_ >= o_.resend_period - 1e-9;
  switch (role_) {
    case NegoRole::kFree:
      break;
    case NegoRole::kCandidate:
      if (now - since_ > o_.candidate_timeout) becomeFree(true);
      break;
    case NegoRole::kHelper:
      if (now - since_ > o_.arrive_timeout + o_.accept_timeout) becomeFree(true);
      break;
    case NegoRole::kInitiator:
      if (partner_ < 0) {
        if (now - since_ >= o_.reply_window - 1e-9 && !replies_.empty()) {
          int best = -1;
          double bc = std::numeric_limits<double>::infinity();
          for (const auto& r : replies_)
            if (r.second < bc || best < 0) best = r.first, bc = r.second;
          partner_ = best;
          award_time_ = now;
          out.push_back(make(NegoKind::kAward, partner_));
          last_send_ = now;
        } else if (resend) {
          if (now - since_ >= o_.reply_window - 1e-9) since_ = now;  // a new window
          out.push_back(make(NegoKind::kInitiate, -1));
          last_send_ = now;
        }
      } else {
        const bool silent = !accepted_ && now - award_time_ > o_.accept_timeout;
        const bool late = now - award_time_ > o_.arrive_timeout;
        if (silent || late) {
          out.push_back(make(NegoKind::kRelease, partner_));
          excluded_[partner_] = now + o_.exclude_time;
          restartSession(now);
        } else if (!accepted_ && resend) {
          out.push_back(make(NegoKind::kAward, partner_));
          last_send_ = now;
        }
      }
      break;
  }
  return out;
}

}  // namespace team
}  // namespace harmonic_nav
