//! A line reader that never grows its buffer past a limit, so a serial line spewing
//! garbage without newlines cannot exhaust memory, and that reuses one buffer.

use std::io::{self, BufRead, ErrorKind};

/// One line read by [`read_line`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// End of input (nothing was read).
    Eof,
    /// A line is in the buffer (without its `\n`).
    Complete,
    /// The line was longer than the limit: its first `limit` bytes are in the buffer
    /// and the rest, up to the `\n`, was discarded.
    TooLong,
}

/// Read one line into `buf` (cleared first), keeping at most `limit` bytes of it.
/// A last line without `\n` counts as a line. `Interrupted` reads are retried.
pub fn read_line(reader: &mut impl BufRead, buf: &mut Vec<u8>, limit: usize) -> io::Result<Line> {
    buf.clear();
    let mut read_any = false;
    let mut too_long = false;
    loop {
        let available = match reader.fill_buf() {
            Ok(b) => b,
            Err(e) if e.kind() == ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if available.is_empty() {
            return Ok(match (read_any, too_long) {
                (false, _) => Line::Eof,
                (true, false) => Line::Complete,
                (true, true) => Line::TooLong,
            });
        }
        read_any = true;
        let newline = available.iter().position(|&b| b == b'\n');
        let chunk = &available[..newline.unwrap_or(available.len())];
        let room = limit - buf.len();
        if chunk.len() > room {
            too_long = true;
        }
        buf.extend_from_slice(&chunk[..chunk.len().min(room)]);
        let used = newline.map_or(available.len(), |i| i + 1);
        reader.consume(used);
        if newline.is_some() {
            return Ok(if too_long {
                Line::TooLong
            } else {
                Line::Complete
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_last_line_and_overlong_lines() {
        let mut input = io::BufReader::with_capacity(4, &b"ab\n0123456789\nlast"[..]);
        let mut buf = Vec::with_capacity(8);
        assert_eq!(read_line(&mut input, &mut buf, 8).unwrap(), Line::Complete);
        assert_eq!(buf, b"ab");
        assert_eq!(read_line(&mut input, &mut buf, 8).unwrap(), Line::TooLong);
        assert_eq!(buf, b"01234567");
        assert_eq!(read_line(&mut input, &mut buf, 8).unwrap(), Line::Complete);
        assert_eq!(buf, b"last");
        assert_eq!(read_line(&mut input, &mut buf, 8).unwrap(), Line::Eof);
        assert_eq!(buf.capacity(), 8);
    }
}
