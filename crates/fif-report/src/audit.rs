//! A drawing backend for tests: it draws nothing and records where every piece of text lands
//! (its box from the real font metrics, anchor and rotation), so a test can check that no tick
//! label, caption or legend entry runs off the image (the clipped "180.0" defect) without
//! comparing pixels.

use std::cell::RefCell;
use std::rc::Rc;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
    text_anchor::{HPos, VPos},
};

/// A recorded piece of text: `[x0, y0, x1, y1]` in pixels and the text.
pub type TextBox = ([i32; 4], String);

/// Records text boxes; everything else is accepted and dropped.
pub struct Audit {
    size: (u32, u32),
    texts: Rc<RefCell<Vec<TextBox>>>,
}

/// Draws with `draw` on a `size` canvas and returns every text drawn, in order.
pub fn texts(
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<Audit, Shift>) -> Result<(), String>,
) -> Vec<TextBox> {
    crate::figure::register_fonts();
    let texts = Rc::new(RefCell::new(Vec::new()));
    let backend = Audit {
        size,
        texts: Rc::clone(&texts),
    };
    draw(backend.into_drawing_area()).expect("the figure draws");
    texts.take()
}

/// The non-blank texts of `texts` whose box is not inside a `size` canvas.
pub fn clipped(texts: &[TextBox], size: (u32, u32)) -> Vec<&TextBox> {
    let (w, h) = (size.0 as i32, size.1 as i32);
    texts
        .iter()
        .filter(|(b, t)| !t.trim().is_empty() && (b[0] < 0 || b[1] < 0 || b[2] > w || b[3] > h))
        .collect()
}

impl DrawingBackend for Audit {
    type ErrorType = std::convert::Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        _: BackendCoord,
        _: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        _: BackendCoord,
        _: BackendCoord,
        _: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let ((x0, y0), (x1, y1)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (w, h) = (x1 - x0, y1 - y0);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -w,
            HPos::Center => -w / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let t = style.transform();
        let (ax, ay) = t.transform(dx, dy);
        let (bx, by) = t.transform(dx + w, dy + h);
        let b = [
            pos.0 + ax.min(bx),
            pos.1 + ay.min(by),
            pos.0 + ax.max(bx),
            pos.1 + ay.max(by),
        ];
        self.texts.borrow_mut().push((b, text.to_string()));
        Ok(())
    }
}
