#pragma once
// The desktop app's preferences, kept with QSettings under "preferences/": the default seed and
// resamples of the analysis and validation views (the CLI's defaults until changed), the PNG
// export scale and resolution (the CLI's 2× at 192 dpi until changed) and the application font.
#include <QDialog>
#include <QFont>

class QFontComboBox;
class QSpinBox;

namespace preylab::gui {

struct Preferences {
  int seed = 1;             // the CLI's --seed default
  int resamples = 100'000;  // the CLI's --resamples default
  int png_scale = 2;        // PNG pixels per CSS pixel of the figure (write_figure's scale)
  int png_dpi = 192;        // PNG resolution metadata (96 dpi × the scale, as write_figure)
  QFont font;               // application font (the platform's by default)
  bool custom_font = false;

  [[nodiscard]] static Preferences load();
  void save() const;
  [[nodiscard]] bool pngAsCli() const { return png_scale == 2 && png_dpi == 192; }
};

class PreferencesDialog : public QDialog {
  Q_OBJECT
 public:
  explicit PreferencesDialog(const Preferences& preferences, QWidget* parent = nullptr);
  [[nodiscard]] Preferences preferences() const;

  QSpinBox* seed;
  QSpinBox* resamples;
  QSpinBox* png_scale;
  QSpinBox* png_dpi;
  QFontComboBox* font_family;
  QSpinBox* font_size;
};

}  // namespace preylab::gui
