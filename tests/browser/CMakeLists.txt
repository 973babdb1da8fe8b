# HTML reports in a real browser (filled in below).
