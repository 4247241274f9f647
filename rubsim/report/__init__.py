"""The rub report: the symptom table (symptoms), its Markdown and figures (writer)."""
