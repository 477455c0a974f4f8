//! A small stroke font for the portrait's labels, so the PNG needs no font file or system
//! font. Glyphs are polylines on a grid 4 units wide and 8 high: baseline at 2, x-height 6,
//! capitals and digits 8, descenders down to 0. A glyph advances 5 units, a space 4.
//! Characters without a glyph are drawn as a box, so a missing one shows.

/// Capitals, digits and punctuation, on a 0–6 grid (lifted to the baseline).
const UPPER: &[(char, &str)] = &[
    ('0', "103041453616050110"),
    ('1', "152620 1030"),
    ('2', "05163645440040"),
    ('3', "0516364544334241301001 1333"),
    ('4', "30360242"),
    ('5', "4606033342413000"),
    ('6', "36160501103041423303"),
    ('7', "064610"),
    ('8', "13040516364544331302011030414233"),
    ('9', "43130405163645413010"),
    ('A', "002640 1333"),
    ('B', "00063645443303 3342413000"),
    ('C', "4536160501103041"),
    ('D', "00063645413000"),
    ('E', "46060040 0333"),
    ('F', "460600 0333"),
    ('G', "45361605011030414323"),
    ('H', "0006 4046 0343"),
    ('I', "1030 1636 2026"),
    ('J', "1646 3631201001"),
    ('K', "0006 4602 1340"),
    ('L', "060040"),
    ('M', "0006234640"),
    ('N', "00064046"),
    ('O', "103041453616050110"),
    ('P', "00063645443303"),
    ('Q', "103041453616050110 2240"),
    ('R', "00063645443303 2340"),
    ('S', "453616050413334241301001"),
    ('T', "0646 2620"),
    ('U', "060110304146"),
    ('V', "062046"),
    ('W', "0610233046"),
    ('X', "0046 0640"),
    ('Y', "062346 2320"),
    ('Z', "06460040"),
    ('.', "2021"),
    (',', "2110"),
    ('-', "1343"),
    ('+', "1343 2224"),
    ('=', "1242 1444"),
    ('(', "36252130"),
    (')', "16252110"),
    ('[', "36161030"),
    (']', "16363010"),
    ('/', "0046"),
    (':', "2122 2425"),
    ('<', "430341"),
    ('>', "034301"),
];

/// Lower case and Greek, on the full 0–8 grid.
const LOWER: &[(char, &str)] = &[
    ('a', "4642 4536160503123243"),
    ('b', "0802 0516364543321203"),
    ('c', "4536160503123243"),
    ('d', "4842 4536160503123243"),
    ('e', "044445361605031242"),
    ('f', "38281712 0636"),
    ('g', "4641301001 4536160504133344"),
    ('h', "0802 0516364542"),
    ('i', "2522 2728"),
    ('j', "3531201001 3738"),
    ('k', "0802 4603 1442"),
    ('l', "282332"),
    ('m', "0602 05162522 25364542"),
    ('n', "0602 0516364542"),
    ('o', "123243453616050312"),
    ('p', "0600 0516364543321203"),
    ('q', "4640 4536160503123243"),
    ('r', "0602 042646"),
    ('s', "4616051434433202"),
    ('t', "18132232 0636"),
    ('u', "0603123243 4642"),
    ('v', "062246"),
    ('w', "0612243246"),
    ('x', "0642 0246"),
    ('y', "0622 4610"),
    ('z', "06460242"),
    ('α', "46332212030516263542"),
    ('θ', "123243473818070312 0545"),
    ('β', "000718283847463515 354443321203"),
    ('\'', "2826"),
];

/// A character's strokes in glyph units (x right, y up), or `None` without a glyph.
pub fn glyph(c: char) -> Option<Vec<Vec<(f64, f64)>>> {
    let parse = |code: &str, lift: f64| -> Vec<Vec<(f64, f64)>> {
        code.split(' ')
            .map(|stroke| {
                let d: Vec<f64> = stroke.bytes().map(|b| (b - b'0') as f64).collect();
                d.chunks(2).map(|p| (p[0], p[1] + lift)).collect()
            })
            .collect()
    };
    UPPER
        .iter()
        .find(|(g, _)| *g == c)
        .map(|(_, code)| parse(code, 2.0))
        .or_else(|| LOWER.iter().find(|(g, _)| *g == c).map(|(_, code)| parse(code, 0.0)))
}

/// Units a glyph advances, and a space.
pub const ADVANCE: f64 = 5.0;
pub const SPACE: f64 = 4.0;
/// Glyph units from the bottom of a descender to the top of a capital.
pub const HEIGHT: f64 = 8.0;

/// The text's strokes in glyph units from its origin (bottom left, at the descender line).
pub fn layout(text: &str) -> Vec<Vec<(f64, f64)>> {
    let mut x = 0.0;
    let mut out = Vec::new();
    for c in text.chars() {
        if c == ' ' {
            x += SPACE;
            continue;
        }
        let strokes = glyph(c).unwrap_or_else(|| vec![vec![(0.0, 2.0), (4.0, 2.0), (4.0, 8.0), (0.0, 8.0), (0.0, 2.0)]]);
        out.extend(strokes.into_iter().map(|s| s.into_iter().map(|(gx, gy)| (gx + x, gy)).collect()));
        x += ADVANCE;
    }
    out
}

/// The text's width in glyph units (no trailing spacing).
pub fn width(text: &str) -> f64 {
    let w: f64 = text.chars().map(|c| if c == ' ' { SPACE } else { ADVANCE }).sum();
    (w - 1.0).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_glyph_stays_in_its_box_and_draws_something() {
        for (c, _) in UPPER.iter().chain(LOWER) {
            let strokes = glyph(*c).unwrap();
            assert!(!strokes.is_empty(), "{c}");
            for s in &strokes {
                assert!(s.len() >= 2, "{c}: a stroke of one point");
                assert!(s.iter().all(|&(x, y)| (0.0..=4.0).contains(&x) && (0.0..=HEIGHT).contains(&y)), "{c}: {s:?}");
            }
        }
        // Capitals and digits stand on the baseline and reach the top.
        for c in "AHT08".chars() {
            let ys: Vec<f64> = glyph(c).unwrap().into_iter().flatten().map(|p| p.1).collect();
            assert_eq!(ys.iter().copied().fold(f64::INFINITY, f64::min), 2.0, "{c}");
            assert_eq!(ys.iter().copied().fold(0.0, f64::max), 8.0, "{c}");
        }
    }

    #[test]
    fn glyphs_are_unique_and_layout_advances() {
        let all: Vec<char> = UPPER.iter().chain(LOWER).map(|(c, _)| *c).collect();
        for (i, c) in all.iter().enumerate() {
            assert!(!all[i + 1..].contains(c), "{c} twice");
        }
        assert_eq!(width("ab c"), 5.0 + 5.0 + 4.0 + 5.0 - 1.0);
        // The second glyph is the first moved right by one advance.
        let one = layout("1");
        let two = layout("11");
        assert_eq!(two.len(), 2 * one.len());
        assert_eq!(two[one.len()][0].0, one[0][0].0 + ADVANCE);
        // A character without a glyph is a box, not nothing.
        assert_eq!(layout("é").len(), 1);
    }
}
