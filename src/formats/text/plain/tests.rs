//! The block path (`plain.rs`) against the line-by-line path, and against `str::parse`.

use crate::formats::{
    read_text, Decimal, FieldDelimiter, Missing, ReadOptions, TextReader, UploadError,
};
use crate::spectral::synthetic::SplitMix64;

/// The bits of every number of `columns`, to compare tables exactly (NaN included).
fn bits(columns: &[Vec<f64>]) -> Vec<Vec<u64>> {
    columns
        .iter()
        .map(|c| c.iter().map(|v| v.to_bits()).collect())
        .collect()
}

/// A plain decimal of 1 to 12 digits (leading zeros, `5.`, `.5`, a sign or none), spelled with
/// `,` or `.`, and its value as `str::parse` reads its point spelling.
fn plain_number(rng: &mut SplitMix64, comma: bool) -> (String, f64) {
    let int = (rng.next_u64() % 7) as usize;
    let frac = (rng.next_u64() % 7) as usize;
    let mut t = String::from(["", "", "-", "+"][(rng.next_u64() % 4) as usize]);
    for _ in 0..int.max(usize::from(frac == 0)) {
        t.push(char::from(b'0' + (rng.next_u64() % 10) as u8));
    }
    if frac > 0 || rng.next_u64() % 8 == 0 {
        t.push('.');
    }
    for _ in 0..frac {
        t.push(char::from(b'0' + (rng.next_u64() % 10) as u8));
    }
    let v = t.parse().unwrap();
    (if comma { t.replace('.', ",") } else { t }, v)
}

/// Cells and lines the block path must leave to the per-line path (which reads or refuses them).
const ODD_CELLS: [&str; 14] = [
    " 1.5",
    "1.5 ",
    "\"2.5\"",
    "",
    "NaN",
    "1e3",
    "2E-1",
    "1234567890123456.5",
    "12345678.12345678",
    "x",
    "-",
    "1.5\r",
    "inf",
    "0x10",
];
const ODD_LINES: [&str; 6] = ["", "# a comment", "   ", "1", "\"1\n2\"", "\u{feff}1"];

/// The block path (`plain.rs`) against the line-by-line path. Fed in one piece, every plain line
/// of a table after its first row goes through the block path; fed a byte at a time, no line is
/// whole in a chunk, so every line is read on its own. Among the plain lines are cells and lines
/// the block path must leave (doubled quotes, exponents, 16 or more digits, missing cells,
/// comments, a wrong column count, the row limit): both readings must give the same table or the
/// same refusal, and a table of plain lines only (quoted, blanks around the delimiters, CRLF)
/// must hold `str::parse`'s numbers.
#[test]
fn the_block_path_reads_every_line_as_the_line_by_line_path() {
    let mut rng = SplitMix64::new(14);
    let mut plain_tables = 0;
    for case in 0..600 {
        let (delimiter, option, comma) = [
            (",", Some(FieldDelimiter::Comma), false),
            (";", Some(FieldDelimiter::Semicolon), false),
            (";", Some(FieldDelimiter::Semicolon), true),
            ("\t", Some(FieldDelimiter::Tab), false),
            ("\t", Some(FieldDelimiter::Tab), true),
            (" ", Some(FieldDelimiter::Whitespace), false),
            (" ", Some(FieldDelimiter::Whitespace), true),
            (",", None, false),
            (";", None, true),
            ("  ", None, false),
        ][case % 10];
        let opts = ReadOptions {
            delimiter: if rng.next_u64() % 2 == 0 {
                option
            } else {
                None
            },
            decimal: if comma { Decimal::Comma } else { Decimal::Auto },
            missing: if rng.next_u64() % 2 == 0 {
                Missing::Interpolate
            } else {
                Missing::Error
            },
            ..ReadOptions::default()
        };
        let width = 1 + (rng.next_u64() % 4) as usize;
        let odd = rng.next_u64() % 3 == 0;
        let crlf = rng.next_u64() % 4 == 0;
        // Plain too: every number quoted, or spaces around the delimiters.
        let quoted = rng.next_u64() % 4 == 0;
        let spaced = rng.next_u64() % 4 == 0;
        let mut text = String::new();
        if rng.next_u64() % 2 == 0 {
            let names: Vec<String> = (0..width).map(|c| format!("z{c}")).collect();
            text.push_str(&names.join(delimiter));
            text.push('\n');
        }
        let mut columns = vec![Vec::new(); width];
        let rows = 1 + (rng.next_u64() % 120) as usize;
        for _ in 0..rows {
            if odd && rng.next_u64() % 40 == 0 {
                text.push_str(ODD_LINES[(rng.next_u64() % ODD_LINES.len() as u64) as usize]);
                text.push('\n');
                continue;
            }
            let cells = if odd && rng.next_u64() % 60 == 0 {
                width + 1
            } else {
                width
            };
            if delimiter == " " && rng.next_u64() % 4 == 0 {
                text.push_str(" \t");
            }
            for c in 0..cells {
                if c > 0 {
                    if spaced && delimiter != " " {
                        text.push(' ');
                    }
                    text.push_str(delimiter);
                    if (spaced || delimiter == " ") && rng.next_u64() % 3 == 0 {
                        text.push_str(if delimiter == "\t" { " " } else { "\t " });
                    }
                }
                if odd && rng.next_u64() % 50 == 0 {
                    text.push_str(ODD_CELLS[(rng.next_u64() % ODD_CELLS.len() as u64) as usize]);
                    continue;
                }
                let (t, v) = plain_number(&mut rng, comma);
                if quoted {
                    text.push('"');
                }
                text.push_str(&t);
                if quoted {
                    text.push('"');
                }
                if let Some(column) = columns.get_mut(c) {
                    column.push(v);
                }
            }
            if (spaced || delimiter == " ") && rng.next_u64() % 4 == 0 {
                text.push(' ');
            }
            text.push_str(if crlf { "\r\n" } else { "\n" });
        }
        let max_rows = if rng.next_u64() % 8 == 0 {
            rows / 2
        } else {
            200
        };
        let read = |size: usize| {
            let mut r = TextReader::with_options(max_rows, &opts).unwrap();
            text.as_bytes()
                .chunks(size)
                .try_for_each(|c| r.feed(c))
                .and_then(|()| r.finish())
        };
        let whole = read(text.len());
        // Debug prints NaN as NaN, so a kept missing cell compares equal to itself.
        let want = format!("{whole:?}");
        assert_eq!(format!("{:?}", read(1)), want, "{text:?}");
        assert_eq!(
            format!("{:?}", read(1 + (rng.next_u64() % 64) as usize)),
            want,
            "{text:?}"
        );
        if !odd && rows <= max_rows {
            let table = whole.unwrap();
            assert_eq!(bits(&table.columns), bits(&columns), "{text:?}");
            plain_tables += 1;
        }
    }
    assert!(plain_tables > 200, "{plain_tables}");
    // Runs of blanks are unbounded: a plain line longer than MAX_LINE_BYTES is refused in one
    // piece as a byte at a time.
    let long = format!(
        "0 1\n1{}2\n3 4\n",
        " ".repeat(crate::formats::MAX_LINE_BYTES)
    );
    let e = read_text(long.as_bytes(), 10).unwrap_err();
    assert!(
        matches!(e, UploadError::Invalid(ref i) if i.field == "line 2"),
        "{e}"
    );
}

/// Large tables (several 64 KiB chunks) of plain lines with, every few lines, one the block path
/// must leave to the per-line path but that the reader takes: quoted fields, CRLF, blanks around
/// the delimiters, exponents, 16 digits, `inf`-free fallbacks, a trailing comment, a comment
/// line, a blank line, a missing cell (`missing=interpolate`). Fed in chunks of 1 byte (no line
/// whole in a chunk: the per-line path alone), 7 bytes, 64 KiB and whole, every reading gives the
/// same bits, those of `str::parse` on the point spelling, and the block path read most rows of
/// the 64 KiB feed.
#[test]
fn chunk_boundaries_never_change_the_block_paths_result() {
    let mut rng = SplitMix64::new(13);
    // (delimiter, option, decimal comma)
    for (delimiter, option, comma) in [
        (",", FieldDelimiter::Comma, false),
        (";", FieldDelimiter::Semicolon, true),
        ("\t", FieldDelimiter::Tab, false),
        (" ", FieldDelimiter::Whitespace, true),
    ] {
        let opts = ReadOptions {
            delimiter: Some(option),
            decimal: if comma {
                Decimal::Comma
            } else {
                Decimal::Point
            },
            missing: Missing::Interpolate,
            ..ReadOptions::default()
        };
        let spell = |t: &str| {
            if comma {
                t.replace('.', ",")
            } else {
                t.to_owned()
            }
        };
        let width = 3;
        let mut text = "station;z1;z2\n".replace(';', delimiter);
        let mut want = vec![Vec::new(); width];
        let mut missing_rows = Vec::new();
        let mut row = 0;
        while text.len() < 300_000 {
            let kind = if rng.next_u64() % 9 == 0 {
                1 + rng.next_u64() % 9
            } else {
                0
            };
            match kind {
                7 => {
                    text.push_str("# a comment line\n");
                    continue;
                }
                8 => {
                    text.push_str(if rng.next_u64() % 2 == 0 {
                        "\n"
                    } else {
                        " \r\n"
                    });
                    continue;
                }
                _ => {}
            }
            let mut cells = Vec::new();
            for (c, column) in want.iter_mut().enumerate() {
                let (t, v) = plain_number(&mut rng, false);
                let (cell, v) = match (kind, c) {
                    (1, _) => (format!("\"{}\"", spell(&t)), v),
                    (3, 1) => (
                        format!("{}e-3", spell(&t)),
                        format!("{t}e-3").parse().unwrap(),
                    ),
                    (4, 2) => {
                        let long = format!("1234567890123456{}", t.trim_start_matches(['+', '-']));
                        (spell(&long), long.parse().unwrap())
                    }
                    (6, 1) => (String::new(), f64::NAN),
                    _ => (spell(&t), v),
                };
                column.push(v);
                cells.push(cell);
            }
            if kind == 6 {
                if delimiter == " " {
                    // No empty cell between blanks: `NaN` instead.
                    cells[1] = "NaN".into();
                }
                missing_rows.push(row);
            }
            let joint = if kind == 2 && delimiter != " " {
                format!(" {delimiter}\t ").replace("\t\t", "\t")
            } else if kind == 2 {
                " \t ".into()
            } else {
                delimiter.into()
            };
            text.push_str(&cells.join(&joint));
            text.push_str(match kind {
                5 => " # a trailing comment\n",
                9 => "\r\n",
                _ => "\n",
            });
            row += 1;
        }
        let want_bits = bits(&want);
        // A size hint, right or wrong, changes nothing read.
        let len = text.len();
        for (size, hint) in [
            (1, None),
            (7, Some(len)),
            (64 * 1024, None),
            (64 * 1024, Some(len)),
            (64 * 1024, Some(len / 10)),
            (64 * 1024, Some(len * 10)),
            (len, Some(len)),
        ] {
            let mut r = TextReader::with_options(usize::MAX, &opts).unwrap();
            if let Some(hint) = hint {
                r.size_hint(hint);
            }
            for chunk in text.as_bytes().chunks(size) {
                r.feed(chunk).unwrap();
            }
            let block_rows = r.plain.rows;
            let table = r.finish().unwrap();
            let label = format!("delimiter {delimiter:?}, chunks of {size}, hint {hint:?}");
            assert!(table.header, "{label}");
            assert_eq!(bits(&table.columns), want_bits, "{label}");
            let rows: Vec<usize> = table.missing.iter().map(|m| m.0).collect();
            assert_eq!(rows, missing_rows, "{label}");
            match size {
                1 => assert_eq!(block_rows, 0, "{label}"),
                7 => {}
                _ => assert!(block_rows > row * 2 / 3, "{label}: {block_rows} of {row}"),
            }
        }
    }
}

/// The capacities a column passes through as `text` is read in 64 KiB chunks with `hint`.
fn capacities(text: &[u8], hint: usize, max_rows: usize) -> (Vec<usize>, usize) {
    let mut r = TextReader::new(max_rows);
    r.size_hint(hint);
    let mut seen = Vec::new();
    for chunk in text.chunks(64 * 1024) {
        r.feed(chunk).unwrap();
        let c = r.table.columns[0].capacity();
        if seen.last() != Some(&c) {
            seen.push(c);
        }
    }
    (seen, r.finish().unwrap().columns[0].len())
}

/// With the text's length as the hint, the columns grow once past the first chunk, to the rows
/// the text holds and at most an eighth more; with a hint ten times too small they still grow
/// geometrically (a quarter at least each time: not a copy a batch); with one ten times too
/// large, never past `max_rows`.
#[test]
fn a_size_hint_sizes_the_columns_once() {
    let rows = 100_000;
    let text = "1234.50,-0.1234\n".repeat(rows);
    let (seen, len) = capacities(text.as_bytes(), text.len(), usize::MAX);
    assert_eq!(len, rows);
    let last = *seen.last().unwrap();
    assert!(last >= rows && last <= rows + rows / 8 + 64, "{seen:?}");
    // The first chunk (4 096 rows) grows by doubling until the estimate (after 4 KiB), which is
    // final: no step after it. (Taken over the rows held alone, without the batch whose bytes it
    // counted, it fell a fifth short and the columns grew again at row 89 984.)
    assert_eq!(seen, [last], "{seen:?}");

    let (seen, len) = capacities(text.as_bytes(), text.len() / 10, usize::MAX);
    assert_eq!(len, rows);
    assert!(seen.windows(2).all(|w| w[1] >= w[0] + w[0] / 4), "{seen:?}");
    assert!(seen.len() < 30, "{seen:?}");

    let max_rows = rows + 10;
    let (seen, len) = capacities(text.as_bytes(), text.len() * 10, max_rows);
    assert_eq!(len, rows);
    assert!(*seen.last().unwrap() <= max_rows, "{seen:?}");
}

/// A profile like the bench's (`bench/load/common.sh`: 2 km at 0.1 m, a random walk to six
/// decimals) with the text's length as the hint: the estimate made in the first chunk is final,
/// and the room it reserves stays within 30 % of the rows, though the first rows are the
/// shortest. (The bench's own file, its rate taken over the rows held without the batch just
/// read, fell short at row 19 126 of 20 000; this walk's longer rows passed even then, by 94
/// rows: the constant-width test above is the one that tells the two estimates apart.)
#[test]
fn the_bench_profile_is_sized_once() {
    let rows = 20_000;
    let mut rng = SplitMix64::new(2026);
    let sigma = (256e-6 * 2.0 * std::f64::consts::PI.powi(2) * 0.1f64.powi(2) * 0.1).sqrt();
    let mut z = 0.0;
    let mut text = String::from("station,elevation\n");
    for i in 0..rows {
        text.push_str(&format!("{:.1},{z:.6}\n", i as f64 * 0.1));
        // Box-Muller: a normal step.
        let (u, v) = (1.0 - rng.next_f64(), rng.next_f64());
        z += sigma * (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos();
    }
    let (seen, len) = capacities(text.as_bytes(), text.len(), usize::MAX);
    assert_eq!(len, rows);
    let last = *seen.last().unwrap();
    assert_eq!(seen, [last], "{seen:?}");
    // At most an eighth over the rate of the first 4.7 KB, whose rows are shorter than the
    // rest (their stations have fewer digits): 25 035 rows here, room never touched.
    assert!(last >= rows && last <= rows + rows * 3 / 10, "{seen:?}");
}
