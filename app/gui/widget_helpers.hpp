#pragma once
// Small conversions shared by the GUI's widgets.
#include <QString>
#include <QTableWidgetItem>
#include <cstddef>
#include <string>

#include "core/table.hpp"

namespace preylab::gui {

// UTF-8 std::string (the engine's text) to QString.
inline QString q(const std::string& text) {
  return QString::fromStdString(text);
}

// "1 run", "3 runs" (core::count_of): the app ships no translation with plural forms, so
// tr("%n run(s)") would show the "(s)".
inline QString count_text(std::size_t n, const std::string& singular,
                          const std::string& plural = "") {
  return QString::fromStdString(core::count_of(n, singular, plural));
}

// A table cell the user can select and copy but not edit.
inline QTableWidgetItem* read_only_item(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace preylab::gui
