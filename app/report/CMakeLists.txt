# app/report: figures (QPainter -> SVG, PNG, PDF) and the self-contained HTML report.
find_package(Qt6 REQUIRED COMPONENTS Gui Svg)
find_package(PNG REQUIRED)  # figures are encoded with libpng directly (figures.cpp, write_png)
add_library(preylab_report
  calibration_report.cpp
  figures.cpp
  robot_timeline.cpp
  histogram_export.cpp
  html_report.cpp
  report_builder.cpp
)
target_link_libraries(preylab_report PUBLIC preylab_analysis preylab_usecases Qt6::Gui Qt6::Svg PRIVATE PNG::PNG)
preylab_warnings(preylab_report)
