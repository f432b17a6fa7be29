#include "app/gui/preferences.hpp"

#include <QApplication>
#include <QDialogButtonBox>
#include <QFontComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>

namespace preylab::gui {

Preferences Preferences::load() {
  const QSettings settings;
  Preferences p;
  p.seed = settings.value(QStringLiteral("preferences/seed"), p.seed).toInt();
  p.resamples = settings.value(QStringLiteral("preferences/resamples"), p.resamples).toInt();
  p.png_scale = settings.value(QStringLiteral("preferences/pngScale"), p.png_scale).toInt();
  p.png_dpi = settings.value(QStringLiteral("preferences/pngDpi"), p.png_dpi).toInt();
  p.custom_font = settings.contains(QStringLiteral("preferences/font"));
  p.font = p.custom_font ? settings.value(QStringLiteral("preferences/font")).value<QFont>()
                         : QApplication::font();
  return p;
}

void Preferences::save() const {
  QSettings settings;
  settings.setValue(QStringLiteral("preferences/seed"), seed);
  settings.setValue(QStringLiteral("preferences/resamples"), resamples);
  settings.setValue(QStringLiteral("preferences/pngScale"), png_scale);
  settings.setValue(QStringLiteral("preferences/pngDpi"), png_dpi);
  if (custom_font)
    settings.setValue(QStringLiteral("preferences/font"), font);
  else
    settings.remove(QStringLiteral("preferences/font"));
}

PreferencesDialog::PreferencesDialog(const Preferences& preferences, QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("Preferences"));
  setObjectName(QStringLiteral("preferencesDialog"));
  seed = new QSpinBox;
  seed->setRange(0, 2'000'000'000);
  seed->setValue(preferences.seed);
  resamples = new QSpinBox;
  resamples->setRange(100, 100'000'000);
  resamples->setSingleStep(10'000);
  resamples->setGroupSeparatorShown(true);
  resamples->setValue(preferences.resamples);
  png_scale = new QSpinBox;
  png_scale->setRange(1, 8);
  png_scale->setSuffix(QStringLiteral("×"));
  png_scale->setValue(preferences.png_scale);
  png_dpi = new QSpinBox;
  png_dpi->setRange(72, 1200);
  png_dpi->setSuffix(tr(" dpi"));
  png_dpi->setValue(preferences.png_dpi);
  font_family = new QFontComboBox;
  font_family->setCurrentFont(preferences.font);
  font_size = new QSpinBox;
  font_size->setRange(6, 32);
  font_size->setSuffix(tr(" pt"));
  font_size->setValue(preferences.font.pointSize() > 0 ? preferences.font.pointSize() : 10);

  auto* form = new QFormLayout;
  form->addRow(tr("Default &seed:"), seed);
  form->addRow(tr("Default &resamples:"), resamples);
  form->addRow(tr("PNG export si&ze:"), png_scale);
  form->addRow(tr("PNG export &DPI:"), png_dpi);
  form->addRow(tr("&Font:"), font_family);
  form->addRow(tr("Font si&ze:"), font_size);
  auto* note =
      new QLabel(tr("PNG at 2× and 192 dpi is what the preylab CLI writes; SVG and PDF "
                    "are unaffected. Seed and resamples apply to the option fields of "
                    "the Analysis and Validation views."));
  note->setWordWrap(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel |
                                       QDialogButtonBox::RestoreDefaults);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this, [this] {
    const Preferences defaults;
    seed->setValue(defaults.seed);
    resamples->setValue(defaults.resamples);
    png_scale->setValue(defaults.png_scale);
    png_dpi->setValue(defaults.png_dpi);
  });
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(note);
  layout->addWidget(buttons);
}

Preferences PreferencesDialog::preferences() const {
  Preferences p;
  p.seed = seed->value();
  p.resamples = resamples->value();
  p.png_scale = png_scale->value();
  p.png_dpi = png_dpi->value();
  p.font = font_family->currentFont();
  p.font.setPointSize(font_size->value());
  p.custom_font = true;
  return p;
}

}  // namespace preylab::gui
