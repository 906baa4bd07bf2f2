//! The FMU's icon `model.png` (FMI 2.0 §2.3: "optional image file of FMU icon") and the
//! schematic of the documentation: the actuator's power path drawn side-on — anchor, motor,
//! brake, pinion and gear, ball screw and rod, horn, control surface on its hinge. Drawn with
//! plotters' SVG backend and rasterised by the report's one rendering path
//! ([`crate::report::chart::svg_to_png`]), so icon and page show the same drawing.

use super::ExchangeError;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width and height of `model.png` in pixels (square; FMI 2.0 gives no size, 100 × 100 is
/// the usual icon size of Modelica tools).
pub const ICON_SIZE: u32 = 100;

const MOTOR: RGBColor = RGBColor(31, 119, 180);
const BRAKE: RGBColor = RGBColor(214, 39, 40);
const GEARS: RGBColor = RGBColor(255, 127, 14);
const SCREW: RGBColor = RGBColor(110, 110, 110);
const SURFACE: RGBColor = RGBColor(44, 160, 44);

/// The schematic as an SVG document of `size` × `size` pixels, drawn on a 100 × 100 grid.
pub fn schematic_svg(size: u32) -> Result<String, ExchangeError> {
    let s = f64::from(size) / 100.0;
    let at = |x: f64, y: f64| ((x * s).round() as i32, (y * s).round() as i32);
    let px = |v: f64| ((v * s).round() as u32).max(1);
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (size, size)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let line = |c: RGBColor, w: f64| ShapeStyle {
            color: c.to_rgba(),
            filled: false,
            stroke_width: px(w),
        };
        // structure the actuator is anchored to: a wall with hatching
        root.draw(&PathElement::new(
            vec![at(5.0, 52.0), at(5.0, 84.0)],
            line(BLACK, 1.5),
        ))
        .map_err(err)?;
        for k in 0..5 {
            let y = 54.0 + 6.0 * f64::from(k);
            root.draw(&PathElement::new(
                vec![at(5.0, y), at(2.0, y + 4.0)],
                line(BLACK, 1.0),
            ))
            .map_err(err)?;
        }
        // motor (box marked M) and the brake on its shaft
        root.draw(&Rectangle::new(
            [at(7.0, 58.0), at(27.0, 78.0)],
            MOTOR.filled(),
        ))
        .map_err(err)?;
        let label = TextStyle::from(("sans-serif", px(14.0)).into_font().style(FontStyle::Bold))
            .color(&WHITE)
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text("M", &label, at(17.0, 68.0)).map_err(err)?;
        root.draw(&Rectangle::new(
            [at(27.0, 61.0), at(31.0, 75.0)],
            BRAKE.filled(),
        ))
        .map_err(err)?;
        // pinion on the motor shaft, gear on the screw shaft, in mesh
        root.draw(&Circle::new(at(36.0, 68.0), px(5.0), GEARS.filled()))
            .map_err(err)?;
        root.draw(&Circle::new(at(36.0, 55.0), px(8.0), line(GEARS, 2.5)))
            .map_err(err)?;
        // ball screw: shaft with its thread, the nut and the rod to the horn
        root.draw(&Rectangle::new(
            [at(44.0, 53.0), at(70.0, 57.0)],
            SCREW.filled(),
        ))
        .map_err(err)?;
        for k in 0..6 {
            let x = 46.0 + 4.0 * f64::from(k);
            root.draw(&PathElement::new(
                vec![at(x, 52.0), at(x + 2.0, 58.0)],
                line(WHITE, 1.0),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new(
            [at(60.0, 50.0), at(66.0, 60.0)],
            SCREW.mix(0.6).filled(),
        ))
        .map_err(err)?;
        root.draw(&PathElement::new(
            vec![at(66.0, 55.0), at(80.0, 55.0)],
            line(BLACK, 2.5),
        ))
        .map_err(err)?;
        // control surface hanging from its hinge O, driven through the horn O-P
        root.draw(&Polygon::new(
            vec![
                at(83.0, 36.0),
                at(91.0, 36.0),
                at(97.0, 96.0),
                at(89.0, 96.0),
            ],
            SURFACE.filled(),
        ))
        .map_err(err)?;
        root.draw(&PathElement::new(
            vec![at(80.0, 55.0), at(87.0, 38.0)],
            line(BLACK, 2.0),
        ))
        .map_err(err)?;
        root.draw(&Circle::new(at(87.0, 38.0), px(3.0), WHITE.filled()))
            .map_err(err)?;
        root.draw(&Circle::new(at(87.0, 38.0), px(3.0), line(BLACK, 1.5)))
            .map_err(err)?;
        root.draw(&Circle::new(at(80.0, 55.0), px(2.0), BLACK.filled()))
            .map_err(err)?;
        // name
        let title = TextStyle::from(("sans-serif", px(22.0)).into_font().style(FontStyle::Bold))
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        root.draw_text("EMA", &title, at(40.0, 20.0)).map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The icon as a PNG of `size` × `size` pixels.
pub fn png(size: u32) -> Result<Vec<u8>, ExchangeError> {
    Ok(crate::report::chart::svg_to_png(&schematic_svg(size)?)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes a PNG into (width, height, RGBA pixels).
    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
            .read_info()
            .expect("a PNG header");
        let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
        let info = reader.next_frame(&mut buf).expect("a PNG frame");
        buf.truncate(info.buffer_size());
        assert_eq!(info.color_type, png::ColorType::Rgba);
        (info.width, info.height, buf)
    }

    #[test]
    fn the_icon_is_a_png_of_the_declared_size_showing_the_drawing() {
        let (w, h, pixels) = decode(&png(ICON_SIZE).unwrap());
        assert_eq!((w, h), (ICON_SIZE, ICON_SIZE));
        let at = |x: u32, y: u32| {
            let i = 4 * (y * w + x) as usize;
            (pixels[i], pixels[i + 1], pixels[i + 2])
        };
        // the motor box, the surface and an empty corner where the grid puts them
        assert_eq!(at(12, 74), (MOTOR.0, MOTOR.1, MOTOR.2));
        assert_eq!(at(92, 80), (SURFACE.0, SURFACE.1, SURFACE.2));
        assert_eq!(at(98, 2), (255, 255, 255));
        // the title is drawn: dark pixels where "EMA" is written
        let dark = (30..50)
            .flat_map(|x| (14..26).map(move |y| (x, y)))
            .filter(|&(x, y)| at(x, y).0 < 100)
            .count();
        assert!(dark > 20, "{dark} dark pixels in the title");
    }

    #[test]
    fn the_schematic_scales_to_any_size() {
        let svg = schematic_svg(300).unwrap();
        assert!(svg.contains("width=\"300\"") && svg.contains("height=\"300\""));
        let (w, h, _) = decode(&crate::report::chart::svg_to_png(&svg).unwrap());
        assert_eq!((w, h), (300, 300));
    }
}
