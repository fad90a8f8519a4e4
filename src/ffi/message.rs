//! Text across the boundary without allocating: the last error of each
//! thread in a fixed buffer, and strings copied into the caller's buffers,
//! NUL-terminated and cut at a character's boundary.

use std::cell::RefCell;
use std::fmt::Write;

/// Room for a message (bytes); a longer one is cut.
const ROOM: usize = 1024;

/// A message in a fixed buffer.
struct Message {
    buf: [u8; ROOM],
    len: usize,
}

impl Write for Message {
    /// Appends what fits, cut at a character's boundary.
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let room = ROOM - self.len;
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        self.buf[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
        self.len += n;
        Ok(())
    }
}

thread_local! {
    static LAST: RefCell<Message> = const { RefCell::new(Message { buf: [0; ROOM], len: 0 }) };
}

/// Makes `why` this thread's last error.
pub fn set(why: std::fmt::Arguments<'_>) {
    LAST.with_borrow_mut(|m| {
        m.len = 0;
        // Message::write_str never fails.
        let _ = m.write_fmt(why);
    });
}

/// Copies this thread's last error into `out` ([`copy`]); its full length.
pub fn last(out: &mut [u8]) -> usize {
    LAST.with_borrow(|m| {
        // The buffer holds whole characters only.
        let text = std::str::from_utf8(&m.buf[..m.len]).unwrap_or("");
        copy(text, out);
        m.len
    })
}

/// Copies `text` into `out`, NUL-terminated, cut at a character's
/// boundary to fit (nothing if `out` is empty).
pub fn copy(text: &str, out: &mut [u8]) {
    let Some(room) = out.len().checked_sub(1) else {
        return;
    };
    let mut n = text.len().min(room);
    while !text.is_char_boundary(n) {
        n -= 1;
    }
    out[..n].copy_from_slice(&text.as_bytes()[..n]);
    out[n] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_cut_at_a_character_and_terminated() {
        let mut out = [0xffu8; 4];
        copy("θ1θ", &mut out);
        // θ is two bytes: "θ1" fits in three, then the NUL.
        assert_eq!(&out, b"\xce\xb81\0");
        set(format_args!("{}", "é".repeat(ROOM)));
        let mut big = [0u8; 2 * ROOM];
        let n = last(&mut big);
        assert_eq!(n, ROOM, "whole characters only");
        assert_eq!(big[n], 0);
        // Cut inside a character, in a later piece of the message: back to
        // the character's start, within the room left.
        set(format_args!("a{}", "é".repeat(ROOM)));
        let n = last(&mut big);
        assert_eq!(n, ROOM - 1, "'a' and 511 whole é");
        assert!(std::str::from_utf8(&big[..n]).is_ok());
        set(format_args!("{}{}", "x".repeat(ROOM - 10), "y".repeat(100)));
        assert_eq!(
            last(&mut big),
            ROOM,
            "the second piece cut to the room left"
        );
        let mut four = [0xffu8; 4];
        copy("θθ", &mut four);
        assert_eq!(
            &four[..3],
            b"\xce\xb8\0",
            "the second θ does not fit in three bytes"
        );
    }
}
