// harmonic_nav_steering's section on seed 000's approach direction (a point goal in open
// space, field log|q - g|): the steepest path against the approach strategy and the whole-path
// bias for the eight compass headings, with the pictures.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "harmonic_nav/core/steering/approach.hpp"
#include "scene.hpp"

namespace steering_tool {  // scene.hpp's names (harmonic_nav, fields, steering, Colour)

// ------------------------------------------------------------------------------------------
// Seed 000: the approach direction.
inline void sectionApproach() {
  std::printf(
      "\n## Goal approach direction (seed 000), point goal in open space, field log|q - g|\n\n");
  const Vec2 goal(0, 0);
  LambdaField f([goal](const Vec2& q) { return 0.5 * std::log((q - goal).squaredNorm()); },
                [goal](const Vec2& q) { return Vec2((q - goal) / (q - goal).squaredNorm()); });
  RolloutOptions o;
  o.step = 0.02;
  o.goal_tolerance = 0.08;
  o.max_steps = 5000;
  // The open-field figure of docs/steering.md was made with a 0.5 m radius and lookahead.
  ApproachOptions ao;
  ao.turning_radius = 0.5;
  ao.lookahead = 0.5;
  std::printf(
      "step 0.02 m, goal tolerance 0.08 m, cone margin %.0f°, turning radius %.2f m, switch angle "
      "%.0f°;\n"
      "heading error = heading of the last step minus the required approach heading\n\n",
      deg(ao.cone_margin), ao.turning_radius, deg(ao.switch_angle));
  auto finalHeading = [](const std::vector<Vec2>& p) {
    return headingOf(p.back() - p[p.size() - 2]);
  };
  const View v{-3.5, -3.0, 3.0, 3.0, 0.01};
  const Colour cols[8] = {kRed, kOrange, kWhite, kCyan, kMagenta, kBlue, Colour{0, 160, 0}, kBlack};
  for (const Vec2& start : {Vec2(-3, 0.7), Vec2(0.5, -2.5)}) {
    std::printf(
        "start (%.1f, %.1f)\n\n| approach | steepest err° | strategy err° | whole-path bias err° | "
        "strategy length | extra length | phases opp/turn/aligned |\n",
        start.x(), start.y());
    std::printf(
        "|----------|---------------|---------------|----------------------|-----------------|-----"
        "---------|-------------------------|\n");
    const RolloutResult plain = rollout(f, start, goal, o);
    RgbImage img = drawScene(f, v, {});
    RgbImage bad = drawScene(f, v, {});
    double worst = 0;
    int idx = 0;
    for (Preposition p : compassPrepositions()) {
      const double th = compassHeading(p);
      ApproachFilter af(goal, th, ao);
      const RolloutResult r = rollout(f, start, goal, o, [&](const Vec2& q, const FieldSample& s) {
        return af.direction(q, s.gradient, o.step);
      });
      const RolloutResult whole =
          rollout(f, start, goal, o, [&](const Vec2&, const FieldSample& s) {
            BiasOptions bo;
            bo.cone_margin = ao.cone_margin;
            return biasedDirection(s.gradient, p, bo);
          });
      const double e_plain = deg(wrapAngle(finalHeading(plain.path) - th));
      const double e =
          r.status == RolloutStatus::kReached ? deg(wrapAngle(finalHeading(r.path) - th)) : NAN;
      const double e_whole = whole.status == RolloutStatus::kReached
                                 ? deg(wrapAngle(finalHeading(whole.path) - th))
                                 : NAN;
      worst = std::max(worst, std::isnan(e) ? 180.0 : std::abs(e));
      std::printf("| %-8s | %13.1f | %13.1f | %13.1f %-6s | %13.2f m | %10.2f m | %7d/%d/%d |\n",
                  toString(p), e_plain, e, e_whole,
                  whole.status == RolloutStatus::kReached ? "" : toString(whole.status),
                  r.metrics.length, r.metrics.length - plain.metrics.length, af.phaseSteps()[1],
                  af.phaseSteps()[2], af.phaseSteps()[3]);
      drawTrack(img, v, r.path, cols[idx]);
      if (p == Preposition::kS || p == Preposition::kSW || p == Preposition::kW ||
          p == Preposition::kNW)
        drawTrack(bad, v, whole.path, cols[idx]);
      ++idx;
    }
    std::printf("\nworst strategy error: %.1f° (target <= 10°); straight-line length %.2f m\n\n",
                worst, plain.metrics.length);
    // Failure mode 2: bias opposite to the approach without ever turning it (oscillation).
    for (Preposition p : {Preposition::kE, Preposition::kN}) {
      const double th = compassHeading(p);
      RolloutOptions oo = o;
      oo.max_steps = 1500;
      const RolloutResult osc = rollout(f, start, goal, oo, [&](const Vec2&, const FieldSample& s) {
        const DescendingCone c = descendingCone(s.gradient, ao.cone_margin);
        return c.valid ? unitAt(c.project(th + kPi)) : Vec2::Zero();
      });
      std::printf("opposite bias never turned, approach %s: %s, heading error %.1f°\n", toString(p),
                  osc.summary().c_str(), deg(wrapAngle(finalHeading(osc.path) - th)));
      drawTrack(bad, v, osc.path, Colour{90, 90, 90});
    }
    drawTrack(img, v, plain.path, Colour{128, 128, 128});
    mark(img, v, start, kBlue, 1, 6);
    mark(img, v, goal, kBlack, 1, 6);
    mark(bad, v, start, kBlue, 1, 6);
    mark(bad, v, goal, kBlack, 1, 6);
    char name[64];
    std::snprintf(name, sizeof name, "approach_%s.png",
                  start.x() < 0 ? "west_start" : "south_start");
    save(img, name);
    std::snprintf(name, sizeof name, "approach_failure_modes_%s.png",
                  start.x() < 0 ? "west_start" : "south_start");
    save(bad, name);
    std::printf("\n");
  }
}

}  // namespace steering_tool
