#include "app/report/calibration_report.hpp"

#include <QBuffer>
#include <QFont>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/report/figures.hpp"
#include "core/text.hpp"
#include "sim/params.hpp"

namespace preylab::report {

namespace {

using calibration::CalibrationOutcome;
using calibration::CalibrationSetup;
using calibration::ConclusionKind;
using calibration::Generation;
using calibration::HeldOutSeed;
using calibration::Particle;
using calibration::TargetCell;
using calibration::Targets;

std::string escape(const std::string& text) {
  return core::html_escape(text);
}

// Fixed decimals for the report's tables ("%.*f"); ∞ / NA for non-finite values.
std::string fixed(double value, int digits) {
  if (!std::isfinite(value))
    return value > 0 ? "∞" : "NA";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

const QColor kSeries(0x00, 0x72, 0xB2);  // the figures' first palette colour
const QColor kChosen(0xD6, 0x27, 0x28);  // the chosen value (red)
const QColor kAxis(0x44, 0x44, 0x44);

QFont pixel_font(int pixels) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setPixelSize(pixels);
  return f;
}

// A w x h figure painted by `paint`, as SVG text to inline (without the XML declaration).
template <class Paint>
std::string painted_svg(int w, int h, const std::string& title, Paint paint) {
  ensure_rendering();
  QBuffer buffer;
  buffer.open(QIODevice::WriteOnly);
  QSvgGenerator svg;
  svg.setOutputDevice(&buffer);
  svg.setSize(QSize(w, h));
  svg.setViewBox(QRect(0, 0, w, h));
  svg.setResolution(96);
  svg.setTitle(QString::fromStdString(title).toHtmlEscaped());
  QPainter painter(&svg);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.fillRect(QRectF(0, 0, w, h), Qt::white);
  painter.setFont(pixel_font(13));
  painter.drawText(QRectF(0, 2, w, 18), Qt::AlignCenter, QString::fromStdString(title));
  paint(painter);
  painter.end();
  const std::string text = buffer.data().toStdString();
  const auto start = text.find("<svg");
  return start == std::string::npos ? text : text.substr(start);
}

// A line chart of one series over generations (x = 0..n-1), 320 x 200 px.
std::string line_chart(const std::string& title, const std::string& y_label,
                       const std::vector<double>& values) {
  constexpr double w = 320, h = 200, left = 50, right = 10, top = 24, bottom = 34;
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v))
      finite.push_back(v);
  const double lo =
      std::min(0.0, finite.empty() ? 0.0 : *std::min_element(finite.begin(), finite.end()));
  double hi = finite.empty() ? 1.0 : *std::max_element(finite.begin(), finite.end());
  if (hi - lo < 1e-12)
    hi = lo + 1.0;
  const auto n = static_cast<double>(std::max<std::size_t>(values.size(), 2) - 1);
  const auto px = [&](double i) { return left + (w - left - right) * i / n; };
  const auto py = [&](double v) { return h - bottom - (h - top - bottom) * (v - lo) / (hi - lo); };
  return painted_svg(static_cast<int>(w), static_cast<int>(h), title, [&](QPainter& p) {
    p.setPen(QPen(kAxis, 1));
    p.drawLine(QPointF(left, h - bottom), QPointF(w - right, h - bottom));
    p.drawLine(QPointF(left, top), QPointF(left, h - bottom));
    p.setFont(pixel_font(10));
    for (int k = 0; k <= 2; ++k) {
      const double v = lo + (hi - lo) * k / 2.0;
      p.drawText(QRectF(0, py(v) - 7, left - 4, 14), Qt::AlignRight | Qt::AlignVCenter,
                 QString::fromStdString(fixed(v, 2)));
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double x = px(static_cast<double>(i));
      p.drawText(QRectF(x - 15, h - bottom + 3, 30, 14), Qt::AlignCenter, QString::number(i));
    }
    p.setFont(pixel_font(11));
    p.drawText(QRectF(left, h - 16, w - left - right, 14), Qt::AlignCenter,
               QStringLiteral("generation"));
    p.save();
    p.translate(12, (top + h - bottom) / 2);
    p.rotate(-90);
    p.drawText(QRectF(-60, -8, 120, 16), Qt::AlignCenter, QString::fromStdString(y_label));
    p.restore();
    QPainterPath line;
    bool started = false;
    p.setPen(Qt::NoPen);
    p.setBrush(kSeries);
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i]))
        continue;
      const QPointF at(px(static_cast<double>(i)), py(values[i]));
      started ? line.lineTo(at) : line.moveTo(at);
      started = true;
      p.drawEllipse(at, 3, 3);
    }
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(kSeries, 2));
    p.drawPath(line);
  });
}

// Weighted histogram of one parameter over the prior's range, 20 bins, the chosen value marked.
std::string marginal_histogram(const std::string& title, const std::vector<double>& values,
                               const std::vector<double>& weights, double low, double high,
                               double chosen) {
  constexpr double w = 320, h = 170, left = 12, right = 12, top = 24, bottom = 30;
  constexpr int bins = 20;
  std::vector<double> mass(bins, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int b =
        std::clamp(static_cast<int>((values[i] - low) / (high - low) * bins), 0, bins - 1);
    mass[static_cast<std::size_t>(b)] += weights[i];
  }
  const double top_mass = std::max(1e-12, *std::max_element(mass.begin(), mass.end()));
  const double bw = (w - left - right) / bins;
  const double cx = left + (w - left - right) * (chosen - low) / (high - low);
  return painted_svg(static_cast<int>(w), static_cast<int>(h), title, [&](QPainter& p) {
    for (int b = 0; b < bins; ++b) {
      const double bh = (h - top - bottom) * mass[static_cast<std::size_t>(b)] / top_mass;
      p.fillRect(QRectF(left + b * bw, h - bottom - bh, bw - 1, bh), QColor(0x9e, 0xca, 0xe1));
    }
    p.setPen(QPen(kAxis, 1));
    p.drawLine(QPointF(left, h - bottom), QPointF(w - right, h - bottom));
    p.setFont(pixel_font(10));
    p.drawText(QRectF(left, h - bottom + 4, 80, 14), Qt::AlignLeft,
               QString::fromStdString(fixed(low, 3)));
    p.drawText(QRectF(w - right - 80, h - bottom + 4, 80, 14), Qt::AlignRight,
               QString::fromStdString(fixed(high, 3)));
    p.setPen(QPen(kChosen, 2));
    p.drawLine(QPointF(cx, top), QPointF(cx, h - bottom));
    p.drawText(QRectF(cx - 60, h - 13, 120, 13), Qt::AlignCenter,
               QString::fromStdString("chosen " + fixed(chosen, 3)));
  });
}

}  // namespace

std::string calibration_report_html(const CalibrationSetup& setup,
                                    const CalibrationOutcome& outcome) {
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
  html << "</table>\n<div>" << line_chart("Tolerance epsilon", "epsilon", eps)
       << line_chart("Effective sample size", "ESS", ess)
       << line_chart("Acceptance rate", "acceptance", acc)
       << line_chart("Smallest distance", "distance", best) << "</div>\n";

  html << "<h2>Posterior (last generation) and the chosen set</h2>\n<p>Red line: the chosen value "
          "(weighted mean, 3 significant digits), written to <code>chosen.toml</code>.</p><div>";
  const Generation& last = generations.back();
  for (std::size_t i = 0; i < setup.prior.dimension(); ++i) {
    std::vector<double> values, weights;
    for (const Particle& p : last.particles) {
      values.push_back(p.theta[i]);
      weights.push_back(p.weight);
    }
    html << marginal_histogram(setup.prior.names[i], values, weights, setup.prior.low[i],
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

}  // namespace preylab::report
