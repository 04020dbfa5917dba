//! Delimited text as the programs that write it write it: a byte-order mark, CRLF line ends,
//! quoted fields, and in the locales with a decimal comma `;` between the fields. The readers
//! of heavecomp's CSV inputs (RAO tables, sea-state records, catalogues) take their dialect
//! from their header line.

/// How a file's fields are separated, and so how its numbers are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    /// `,`, or `;` (then the numbers have decimal commas).
    pub separator: char,
}

impl Dialect {
    /// The dialect of a file whose header line is `header`: `;` when the header has `;` and no `,`.
    pub fn of_header(header: &str) -> Dialect {
        let semicolons = header.contains(';') && !header.contains(',');
        Dialect { separator: if semicolons { ';' } else { ',' } }
    }

    /// The dialect of a file with `header` and first row `row`: as [`of_header`](Self::of_header),
    /// and for a file of one column (no separator in its header) `;` when its first row has a
    /// comma and no point (a decimal comma).
    pub fn of_header_and_row(header: &str, row: Option<&str>) -> Dialect {
        let one_column = !header.contains(',') && !header.contains(';');
        match row {
            Some(r) if one_column && r.contains(',') && !r.contains('.') => Dialect { separator: ';' },
            _ => Dialect::of_header(header),
        }
    }

    /// The fields of `line`: split at the separator, trimmed, their surrounding quotes taken off.
    pub fn fields<'a>(&self, line: &'a str) -> Vec<&'a str> {
        line.split(self.separator).map(unquote).collect()
    }

    /// A field as a number (a decimal comma in a `;` file).
    pub fn number(&self, field: &str) -> Option<f64> {
        let field = unquote(field);
        if self.separator == ';' { field.replace(',', ".").parse().ok() } else { field.parse().ok() }
    }
}

/// `text` without a leading byte-order mark.
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A field trimmed and without its surrounding double quotes.
fn unquote(c: &str) -> &str {
    let c = c.trim();
    c.strip_prefix('"').and_then(|c| c.strip_suffix('"')).map_or(c, str::trim)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spreadsheet_line_reads_as_its_comma_twin() {
        let (plain, sheet) = (Dialect::of_header("a,b,c"), Dialect::of_header("\"a\";\"b\";\"c\""));
        assert_eq!(sheet.separator, ';');
        assert_eq!(sheet.fields("\"x\"; 1,5 ;2"), vec!["x", "1,5", "2"]);
        assert_eq!(sheet.number("\"1,5\""), Some(1.5));
        assert_eq!(plain.number(" 2.25 "), Some(2.25));
        assert_eq!(plain.number("1,5"), None);
        assert_eq!(without_bom("\u{feff}a,b"), "a,b");
        // one column: a decimal comma in its first row
        assert_eq!(Dialect::of_header_and_row("bore_mm", Some("\"2,8\"")).number("2,8"), Some(2.8));
        assert_eq!(Dialect::of_header_and_row("bore_mm", Some("2.8")).separator, ',');
    }
}
