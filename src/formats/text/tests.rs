use crate::formats::{
    read_text, Decimal, FieldDelimiter, Missing, ReadOptions, TextReader, UploadError,
};
use crate::spectral::InvalidInput;

fn read_with(text: &[u8], opts: &ReadOptions, size: usize) -> Result<super::Table, UploadError> {
    let mut r = TextReader::with_options(100, opts)?;
    for chunk in text.chunks(size) {
        r.feed(chunk)?;
    }
    r.finish()
}

/// Every chunk size gives what one piece gives (NaN compared as NaN).
fn same_at_every_split(text: &[u8], opts: &ReadOptions) -> String {
    let whole = format!("{:?}", read_with(text, opts, text.len().max(1)));
    for size in 1..text.len() {
        assert_eq!(
            format!("{:?}", read_with(text, opts, size)),
            whole,
            "chunk size {size}"
        );
    }
    whole
}

#[test]
fn reads_every_delimiter_with_header_and_comments() {
    for text in [
        "# profile\nx,z\n0,1\n0.5,2 # trailing\n\n1,3\n",
        "x;z\r\n0;1\r\n0.5;2\r\n1;3",
        "0\t1\n0.5\t 2\n  1    3\n",
        "\"x\",\"z\"\n\"0\",\"1\"\n\"0.5\", 2\n1,\"3\"",
        "x;z\n0;1\n0,5;2\n1;3\n",
        "\u{feff}0\t1\n0,5\t2\n1\t3\n",
    ] {
        let t = read_text(text.as_bytes(), 100).unwrap();
        assert_eq!(
            t.columns,
            vec![vec![0.0, 0.5, 1.0], vec![1.0, 2.0, 3.0]],
            "{text:?}"
        );
    }
}

#[test]
fn lines_split_across_chunks_read_the_same() {
    let text = b"station elevation\n478.00 583.1370\n478.25 583.1337\n478.50 583.1300\n";
    let whole = read_text(text, 100).unwrap();
    for size in 1..text.len() {
        let mut r = TextReader::new(100);
        for chunk in text.chunks(size) {
            r.feed(chunk).unwrap();
        }
        assert_eq!(r.finish().unwrap(), whole, "chunk size {size}");
    }
}

#[test]
fn quoted_fields_split_across_chunks_read_the_same() {
    // Quotes, doubled quotes, a delimiter, a `#` and a newline inside quoted fields.
    let text = b"\"station\r\n(m)\",\"elev \"\"mm\"\", #1\"\r\n\"478,00\";\"583,1370\"\n";
    let semicolons = same_at_every_split(&text[..], &ReadOptions::default());
    assert!(semicolons.contains("Err"), "{semicolons}");
    let text = b"\"station\r\n(m)\",\"elev \"\"mm\"\", #1\"\r\n\"478.00\",\"583.1370\"\n\"478.25\" , 583.1337";
    let t = read_text(text, 100).unwrap();
    assert_eq!(
        t.columns,
        vec![vec![478.0, 478.25], vec![583.137, 583.1337]]
    );
    assert_eq!(t.names, ["station\r\n(m)", "elev \"mm\", #1"]);
    same_at_every_split(text, &ReadOptions::default());
    let decimal = b"\"x\";\"z\"\n\"478,00\";\"583,1370\"\n478,25;\"583,\n";
    let e = read_text(decimal, 100).unwrap_err();
    assert!(
        matches!(e, UploadError::Invalid(ref i) if i.field == "line 3"),
        "{e}"
    );
    same_at_every_split(decimal, &ReadOptions::default());
    let missing = ReadOptions {
        missing: Missing::Interpolate,
        ..ReadOptions::default()
    };
    let gaps = b"x;z\n0;1\n\"0,5\";\"\"\n1;NaN\n1,5;\n2;3\n";
    let t = read_with(gaps, &missing, gaps.len()).unwrap();
    assert_eq!(t.missing, vec![(1, 3), (2, 4), (3, 5)]);
    same_at_every_split(gaps, &missing);
}

#[test]
fn options_fix_the_delimiter_and_the_decimal() {
    let tab = ReadOptions {
        delimiter: Some(FieldDelimiter::Tab),
        missing: Missing::Interpolate,
        ..ReadOptions::default()
    };
    let t = read_with(b"x\ty z\n0\t1\n1\t\n2\t3,5\n", &tab, 64).unwrap();
    assert_eq!(t.names, ["x", "y z"]);
    assert_eq!(t.columns[1][2], 3.5);
    assert!(t.columns[1][1].is_nan());
    let comma = ReadOptions {
        decimal: Decimal::Comma,
        ..ReadOptions::default()
    };
    let t = read_with(b"0 1,5\n1 2,25\n", &comma, 64).unwrap();
    assert_eq!(t.columns, vec![vec![0.0, 1.0], vec![1.5, 2.25]]);
    let both = ReadOptions {
        delimiter: Some(FieldDelimiter::Comma),
        ..comma
    };
    assert!(TextReader::with_options(10, &both).is_err());
}

#[test]
fn rejections_say_where() {
    let e = read_text(b"1,2\n3,x\n", 10).unwrap_err();
    assert_eq!(
        e,
        UploadError::Invalid(InvalidInput::new(
            "line 2, column 2",
            "x",
            "is not a number"
        ))
    );
    let e = read_text(b"1,2\n3\n", 10).unwrap_err();
    assert!(matches!(e, UploadError::Invalid(ref i) if i.field == "line 2"));
    let e = read_text(b"1\n2\nnan\n", 10).unwrap_err();
    assert!(matches!(e, UploadError::Invalid(ref i) if i.field == "line 3, column 1"));
    let e = read_text(b"1,2\n3,\n4,5\n", 10).unwrap_err();
    assert!(
        matches!(e, UploadError::Invalid(ref i) if i.field == "line 2, column 2"),
        "{e}"
    );
    let e = read_text(b"x,y\n\"1,2\n", 10).unwrap_err();
    assert!(
        matches!(e, UploadError::Invalid(ref i) if i.field == "line 2"),
        "{e}"
    );
    let e = read_text(b"1,2\n3,4\"\n", 10).unwrap_err();
    assert!(
        matches!(e, UploadError::Invalid(ref i) if i.field == "line 2"),
        "{e}"
    );
    assert_eq!(
        read_text(b"1\n2\n3\n", 2).unwrap_err(),
        UploadError::TooManySamples { limit: 2 }
    );
    assert!(read_text(b"# nothing\n", 2).is_err());
}

/// The line of every row, whatever is skipped between them (header, comments, blank lines, a
/// quoted row) and however the text is cut into chunks, on the block path (long
/// plain runs) and the per-line path alike.
#[test]
fn every_row_knows_its_line() {
    let mut text = String::from("# survey\nx,z\n");
    let mut want = Vec::new();
    let mut line = 2;
    for i in 0..300 {
        match i {
            40 => {
                text.push_str("\n# gap\n");
                line += 2;
            }
            120 => {
                // A quoted row (the per-line path) after three blank lines.
                text.push_str("\n\n\n\"120\",\"1\"\n");
                line += 4;
                want.push(line);
                continue;
            }
            _ => {}
        }
        line += 1;
        text.push_str(&format!("{i},{}\n", i % 7));
        want.push(line);
    }
    let opts = ReadOptions::default();
    for size in [1, 7, 64, 4096, text.len()] {
        let t = read_with_rows(text.as_bytes(), &opts, size);
        let got: Vec<usize> = (0..t.columns[0].len())
            .map(|r| t.lines.line_of(r))
            .collect();
        assert_eq!(got, want, "chunk size {size}");
    }
}

fn read_with_rows(text: &[u8], opts: &ReadOptions, size: usize) -> super::Table {
    let mut r = TextReader::with_options(1000, opts).unwrap();
    for chunk in text.chunks(size) {
        r.feed(chunk).unwrap();
    }
    r.finish().unwrap()
}
