# Every key and its default: labelprop.config.report.ReportConfig (docs/config.md); this option
# changes none of them.
