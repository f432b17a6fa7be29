<?xml version="1.0" encoding="UTF-8"?>
<!-- The study file type. A study is an SQLite database whose header carries preylab's
     application id "PRLB" (PRAGMA application_id = 0x50524c42, big-endian at byte 68), so a
     study is recognised by content whatever its name, and no other SQLite file is claimed. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-preylab-study">
    <comment>preylab study</comment>
    <sub-class-of type="application/vnd.sqlite3"/>
    <generic-icon name="preylab"/>
    <glob pattern="*.preylab"/>
    <magic priority="80">
      <match type="string" value="SQLite format 3" offset="0">
        <match type="big32" value="0x50524c42" offset="68"/>
      </match>
    </magic>
  </mime-type>
</mime-info>
