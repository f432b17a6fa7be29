#pragma once
// A small emulated lab session written with the project's own writers (parsers::write_rcx,
// write_instance): four RCX downloads of one run and its instance. Used by the wizard tests that
// check mapping pre-fill and diagnostics; the end-to-end test imports sample_logs/ instead.
#include <QDir>
#include <QString>
#include <fstream>
#include <string>

#include "parsers/formats.hpp"

namespace preylab::gui::testing {

struct SessionFixture {
  QString folder;
  QString instance_file;
  std::vector<QString> rcx_files;  // robot i+1 in rcx_files[i]
};

// Robot r leaves at 10·r s, grips at 100 + 10·r s, deposits at 200 + 10·r s, parameter update to
// 0.038 (Labella P_l after one success from 0.033: +1·Δ, Δ = 0.005, docs/method.md §5.1), back in
// the nest 1 s later.
inline SessionFixture write_session_fixture(const QString& root, int robots = 4) {
  SessionFixture fixture;
  fixture.folder = root + QStringLiteral("/session");
  QDir().mkpath(fixture.folder);
  core::Instance instance;
  instance.id = "p0.01-s0042";
  instance.prey_probability = 0.01;
  instance.duration_ms = 3'600'000;
  instance.seed = 42;
  for (int i = 0; i < 30; ++i) {
    instance.prey.push_back({static_cast<core::Millis>(i) * 60'000 + 5'000, 50.0 + i, -40.0 + i});
  }
  instance.content_hash = parsers::instance_content_hash(instance);
  fixture.instance_file = fixture.folder + QStringLiteral("/instance-p0.01-s0042.txt");
  {
    std::ofstream out(fixture.instance_file.toStdString(), std::ios::binary);
    parsers::write_instance(out, instance);
  }
  for (int robot = 1; robot <= robots; ++robot) {
    parsers::RcxDownload download;
    download.robot = robot;
    download.program = "labella";
    const std::int64_t t0 = 10'000 * robot;
    download.records = {{1, t0, 1, 0},
                        {2, t0 + 100'000, 2, 0},
                        {3, t0 + 200'000, 3, 0},
                        {4, t0 + 200'000, 6, 380},
                        {5, t0 + 201'000, 5, 0}};
    const QString path = fixture.folder + QStringLiteral("/robot%1.rcx").arg(robot);
    std::ofstream out(path.toStdString(), std::ios::binary);
    parsers::write_rcx(out, download);
    fixture.rcx_files.push_back(path);
  }
  return fixture;
}

}  // namespace preylab::gui::testing
