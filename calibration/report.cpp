#include "calibration/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/table.hpp"

namespace preylab::calibration {

namespace {

// Single quotes too: the SVG here quotes attributes with them.
std::string escape(const std::string& text) {
  return core::html_escape(text);
}

std::string fixed(double value, int digits) {
  if (!std::isfinite(value))
    return value > 0 ? "∞" : "NA";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

// A line chart of one series over generations (x = 0..n-1), 320 x 200 px.
std::string line_chart(const std::string& title, const std::string& y_label,
                       const std::vector<double>& values, bool log_scale) {
  const double w = 320, h = 200, left = 50, right = 10, top = 24, bottom = 34;
  std::vector<double> y;
  y.reserve(values.size());
  for (double v : values)
    y.push_back(log_scale ? std::log10(std::max(v, 1e-12)) : v);
  std::vector<double> finite;
  for (double v : y)
    if (std::isfinite(v))
      finite.push_back(v);
  double lo = finite.empty() ? 0.0 : *std::min_element(finite.begin(), finite.end());
  double hi = finite.empty() ? 1.0 : *std::max_element(finite.begin(), finite.end());
  if (!log_scale)
    lo = std::min(lo, 0.0);
  if (hi - lo < 1e-12)
    hi = lo + 1.0;
  const auto n = static_cast<double>(std::max<std::size_t>(values.size(), 2) - 1);
  const auto px = [&](double i) { return left + (w - left - right) * i / n; };
  const auto py = [&](double v) { return h - bottom - (h - top - bottom) * (v - lo) / (hi - lo); };
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
      << "' role='img' aria-label='" << escape(title) << "'>"
      << "<text x='" << w / 2 << "' y='15' text-anchor='middle' font-size='13'>" << escape(title)
      << "</text><line x1='" << left << "' y1='" << h - bottom << "' x2='" << w - right << "' y2='"
      << h - bottom << "' stroke='#444'/><line x1='" << left << "' y1='" << top << "' x2='" << left
      << "' y2='" << h - bottom << "' stroke='#444'/>";
  for (int k = 0; k <= 2; ++k) {
    const double v = lo + (hi - lo) * k / 2.0;
    svg << "<text x='" << left - 4 << "' y='" << py(v) + 4 << "' text-anchor='end' font-size='10'>"
        << (log_scale ? fixed(std::pow(10.0, v), 3) : fixed(v, 2)) << "</text>";
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    svg << "<text x='" << px(static_cast<double>(i)) << "' y='" << h - bottom + 14
        << "' text-anchor='middle' font-size='10'>" << i << "</text>";
  }
  svg << "<text x='" << (left + w - right) / 2 << "' y='" << h - 4
      << "' text-anchor='middle' font-size='11'>generation</text>"
      << "<text x='12' y='" << (top + h - bottom) / 2
      << "' font-size='11' transform='rotate(-90 12 " << (top + h - bottom) / 2
      << ")' text-anchor='middle'>" << escape(y_label) << "</text>";
  std::string points;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]))
      continue;
    points += fixed(px(static_cast<double>(i)), 1) + "," + fixed(py(y[i]), 1) + " ";
    svg << "<circle cx='" << px(static_cast<double>(i)) << "' cy='" << py(y[i])
        << "' r='3' fill='#1f77b4'/>";
  }
  svg << "<polyline fill='none' stroke='#1f77b4' stroke-width='2' points='" << points
      << "'/></svg>";
  return svg.str();
}

// Weighted histogram of one parameter over the prior's range, 20 bins.
std::string histogram(const std::string& title, const std::vector<double>& values,
                      const std::vector<double>& weights, double low, double high, double chosen) {
  const double w = 320, h = 170, left = 12, right = 12, top = 24, bottom = 30;
  const int bins = 20;
  std::vector<double> mass(bins, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    int b = static_cast<int>((values[i] - low) / (high - low) * bins);
    b = std::clamp(b, 0, bins - 1);
    mass[static_cast<std::size_t>(b)] += weights[i];
  }
  const double top_mass = std::max(1e-12, *std::max_element(mass.begin(), mass.end()));
  const double bw = (w - left - right) / bins;
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
      << "' role='img' aria-label='" << escape(title) << "'><text x='" << w / 2
      << "' y='15' text-anchor='middle' font-size='13'>" << escape(title) << "</text>";
  for (int b = 0; b < bins; ++b) {
    const double bh = (h - top - bottom) * mass[static_cast<std::size_t>(b)] / top_mass;
    svg << "<rect x='" << left + b * bw << "' y='" << h - bottom - bh << "' width='" << bw - 1
        << "' height='" << bh << "' fill='#9ecae1'/>";
  }
  const double cx = left + (w - left - right) * (chosen - low) / (high - low);
  svg << "<line x1='" << cx << "' y1='" << top << "' x2='" << cx << "' y2='" << h - bottom
      << "' stroke='#d62728' stroke-width='2'/><line x1='" << left << "' y1='" << h - bottom
      << "' x2='" << w - right << "' y2='" << h - bottom << "' stroke='#444'/><text x='" << left
      << "' y='" << h - 12 << "' font-size='10'>" << fixed(low, 3) << "</text><text x='"
      << w - right << "' y='" << h - 12 << "' font-size='10' text-anchor='end'>" << fixed(high, 3)
      << "</text><text x='" << cx << "' y='" << h - 2
      << "' font-size='10' text-anchor='middle' fill='#d62728'>chosen " << fixed(chosen, 3)
      << "</text></svg>";
  return svg.str();
}

}  // namespace

std::string report_html(const CalibrationSetup& setup, const CalibrationOutcome& outcome) {
  const Targets& targets = setup.targets;
  const auto& generations = outcome.abc.generations;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>Calibration: "
       << escape(targets.name) << "</title><style>body{font-family:sans-serif;max-width:70em;"
       << "margin:1em auto;padding:0 1em}table{border-collapse:collapse;margin:.5em 0}"
       << "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}"
       << "td.l,th.l{text-align:left}.bad{background:#f7c6c6}.mid{background:#fbe7b5}"
       << ".good{background:#d3ecd3}svg{margin:4px;border:1px solid #ddd}</style></head><body>\n";
  html << "<h1>Calibration against " << escape(targets.name) << "</h1>\n<p>"
       << escape(targets.description) << "</p>\n<p>ABC-SMC (docs/calibration.md): population "
       << setup.abc.population << ", " << generations.size() << " generations, "
       << outcome.abc.evaluations << " model evaluations of " << targets.runs_per_cell
       << " runs per cell, seed " << setup.abc.seed
       << "; stopped: " << escape(outcome.abc.stop_reason) << "; " << fixed(outcome.wall_s, 1)
       << " s wall.</p>\n<p><code>" << escape(setup.command_line) << "</code></p>\n";

  html << "<h2>Generations</h2>\n<table><tr><th>generation</th><th>epsilon</th><th>evaluated</th>"
          "<th>acceptance</th><th>ESS</th><th>min distance</th><th>wall s</th></tr>\n";
  std::vector<double> eps, ess, acc, best;
  for (const Generation& g : generations) {
    double min_d = g.particles.front().distance;
    for (const Particle& p : g.particles)
      min_d = std::min(min_d, p.distance);
    eps.push_back(g.epsilon);
    ess.push_back(g.ess);
    acc.push_back(g.acceptance);
    best.push_back(min_d);
    html << "<tr><td>" << g.t << "</td><td>" << fixed(g.epsilon, 4) << "</td><td>" << g.evaluated
         << "</td><td>" << fixed(g.acceptance, 3) << "</td><td>" << fixed(g.ess, 1) << "</td><td>"
         << fixed(min_d, 4) << "</td><td>" << fixed(g.wall_s, 1) << "</td></tr>\n";
  }
  html << "</table>\n<div>" << line_chart("Tolerance epsilon", "epsilon", eps, false)
       << line_chart("Effective sample size", "ESS", ess, false)
       << line_chart("Acceptance rate", "acceptance", acc, false)
       << line_chart("Smallest distance", "distance", best, false) << "</div>\n";

  html << "<h2>Posterior (last generation) and the chosen set</h2>\n<p>Red line: the chosen value "
          "(weighted mean, 3 significant digits), written to <code>chosen.toml</code>.</p><div>";
  const Generation& last = generations.back();
  for (std::size_t i = 0; i < setup.prior.dimension(); ++i) {
    std::vector<double> values, weights;
    for (const Particle& p : last.particles) {
      values.push_back(p.theta[i]);
      weights.push_back(p.weight);
    }
    html << histogram(setup.prior.names[i], values, weights, setup.prior.low[i],
                      setup.prior.high[i], outcome.chosen[i]);
  }
  html << "</div>\n";
  if (targets.min_delay) {
    html << "<p>Constraint (the prior is truncated to it): min_delay scenario within "
         << fixed(targets.min_delay->target_s, 1) << " ± "
         << fixed(targets.min_delay->tolerance_s, 1) << " s; the chosen set gives "
         << fixed(outcome.min_delay_s, 1) << " s.</p>\n";
  }

  html << "<h2>Held-out check on fresh seeds</h2>\n<p>" << outcome.held_out.size()
       << " seeds never used in fitting, " << targets.held_out_runs
       << " runs per cell. Δ = model − target, capture % points.</p>\n";
  html << "<table><tr><th class='l'>setup</th><th class='l'>strategy</th><th>target</th>";
  for (const HeldOutSeed& h : outcome.held_out)
    html << "<th>seed " << h.k << "</th><th>Δ</th>";
  html << "</tr>\n";
  for (std::size_t c = 0; c < targets.cells.size(); ++c) {
    const TargetCell& cell = targets.cells[c];
    html << "<tr><td class='l'>" << cell.size << "x" << sim::format_number(cell.prey_probability)
         << "</td><td class='l'>" << escape(cell.strategy) << "</td><td>"
         << fixed(cell.capture_percent, 2) << "</td>";
    for (const HeldOutSeed& h : outcome.held_out) {
      const double delta = h.statistics.capture[c] - cell.capture_percent;
      const char* cls = std::fabs(delta) <= 5 ? "good" : std::fabs(delta) <= 10 ? "mid" : "bad";
      html << "<td>" << fixed(h.statistics.capture[c], 2) << "</td><td class='" << cls << "'>"
           << (delta >= 0 ? "+" : "") << fixed(delta, 2) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "<tr><th class='l' colspan='3'>cells within 10 / within 5 points</th>";
  for (const HeldOutSeed& h : outcome.held_out)
    html << "<th colspan='2'>" << h.within_10 << " / " << h.within_5 << " of "
         << targets.cells.size() << "</th>";
  html << "</tr></table>\n";
  if (!targets.conclusions.empty()) {
    html << "<h3>Conclusions</h3>\n<table><tr><th class='l'>conclusion</th>";
    for (const HeldOutSeed& h : outcome.held_out)
      html << "<th>seed " << h.k << ": value</th><th>holds</th>"
           << (targets.session_runs > 0 ? "<th>sessions</th>" : "");
    html << "</tr>\n";
    for (std::size_t c = 0; c < targets.conclusions.size(); ++c) {
      html << "<tr><td class='l'>" << escape(targets.conclusions[c].text) << "</td>";
      for (const HeldOutSeed& h : outcome.held_out) {
        const bool holds = h.statistics.conclusion_holds[c];
        // A count of cells is shown as a count, a p or a fraction to 4 decimals.
        const int decimals = targets.conclusions[c].kind == ConclusionKind::cells_within ? 0 : 4;
        html << "<td>" << fixed(h.statistics.conclusion_value[c], decimals) << "</td><td class='"
             << (holds ? "good" : "bad") << "'>" << (holds ? "yes" : "no") << "</td>";
        if (targets.session_runs > 0)
          html << "<td>" << h.session_holds[c] << " / " << h.sessions << "</td>";
      }
      html << "</tr>\n";
    }
    html << "</table>\n<p>Value: the fraction of setups where an ordering holds, the number of "
            "cells within their points (cells_within), or the test's p (one-tailed tests "
            "Holm-adjusted within their metric and scope).</p>\n";
  }
  html << "</body></html>\n";
  return html.str();
}

}  // namespace preylab::calibration
