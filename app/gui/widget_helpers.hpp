#pragma once
// Small conversions shared by the GUI's widgets.
#include <QString>
#include <QTableWidgetItem>
#include <string>

namespace preylab::gui {

// UTF-8 std::string (the engine's text) to QString.
inline QString q(const std::string& text) {
  return QString::fromStdString(text);
}

// A table cell the user can select and copy but not edit.
inline QTableWidgetItem* read_only_item(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace preylab::gui
