//! A sheet's bill of materials (`NAME-bom.csv`): for each material the laser sheets, pieces and
//! area to cut, then the strands and the bands to buy, then every piece with its laser sheet,
//! its place there and its panels. Each row's band lengths are in the band cut list.

use super::{Material, MaterialLine, PieceLine, Sheet, SheetBands};
use crate::design::FabricationSpec;

/// The bill of a sheet cut on `sheets`, with its bands `bands` and its pieces where they lie,
/// `pieces`, as CSV: each row fills the columns it has. No field holds text from the design (a
/// name may hold a comma).
pub fn sheet_bom_csv(sheets: &[Sheet], fab: &FabricationSpec, bands: &SheetBands, pieces: &[PieceLine]) -> String {
    let mut out = String::from(
        "item,description,thickness_mm,sheets,pieces,area_mm2,strands,sheet,x_mm,y_mm,width_mm,height_mm,panels\n",
    );
    for material in Material::ALL {
        let on: Vec<&Sheet> = sheets.iter().filter(|s| s.material == material).collect();
        let pieces: Vec<_> = on.iter().flat_map(|s| s.pieces.iter().cloned()).collect();
        let line = MaterialLine::of(material, &pieces, fab);
        out += &format!(
            "{},{},{:.2},{},{},{:.1},,,,,,,\n",
            material.key(),
            material.description(),
            line.thickness,
            on.len(),
            line.pieces,
            line.area
        );
    }
    let strands: usize = bands.rows.iter().map(|r| r.strings * r.strands).sum();
    out += &format!(
        "band strands,latex band strands for every row's strings (lengths per row in the band cut list),,,,,{strands},,,,,,\n"
    );
    let buy = &bands.purchase;
    out += &format!(
        "bands to buy,Mobilon Band {0:.0} latex bands ({0:.0} mm flat; cut open each gives {1}),,,{2},,,,,,,,\n",
        buy.flat_length,
        super::strands(buy.strands_per_band),
        buy.bands
    );
    for line in pieces {
        out += &format!(
            "{},{},,,1,{:.1},,{},{:.2},{:.2},{:.2},{:.2},{}\n",
            line.name,
            line.material,
            line.area,
            line.sheet,
            line.position[0],
            line.position[1],
            line.size[0],
            line.size[1],
            line.panels.join(" ")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::layers::{layout, piece_lines, sheet_bands, sheet_base};

    #[test]
    fn the_bill_counts_every_piece_and_strand_of_a_sheet() {
        let text = "name = \"bill\"\n[pattern]\nalpha = 60\nbeta = 45\na = 25\nc = 20\nrest_psi = 60\n\
                    [strings]\nmodulus = 12.0\narea = 3.0\n[tessellation]\nrows = 2\ncolumns = 3\n";
        let design = Design::from_toml(text, "bill").unwrap();
        let base = sheet_base(&design).unwrap();
        let sheets = layout(&base.pieces, design.fabrication()).unwrap();
        let bands = sheet_bands(&design, &base.anchors).unwrap();
        let lines = piece_lines(&sheets, true);
        let csv = sheet_bom_csv(&sheets, design.fabrication(), &bands, &lines);
        let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
        let base_row = rows.iter().find(|r| r[0] == "base").unwrap();
        assert_eq!(base_row[4].parse::<usize>().unwrap(), base.net.pieces.len(), "{csv}");
        let base_sheets = sheets.iter().filter(|s| s.material == Material::Base).count();
        assert_eq!(base_row[3].parse::<usize>().unwrap(), base_sheets);
        // 2 rows x 3 columns x 2 strings of 3 strands (A_s = 3 mm² of 2 x 0.3 mm strands, halved).
        let strands = rows.iter().find(|r| r[0] == "band strands").unwrap();
        assert_eq!(strands[6], "36", "{csv}");
        let buy = rows.iter().find(|r| r[0] == "bands to buy").unwrap();
        assert_eq!(buy[4].parse::<usize>().unwrap(), bands.purchase.bands);
        assert!(bands.purchase.bands * bands.purchase.strands_per_band >= 36);
        // Then every piece, once, on its sheet.
        let listed: Vec<&Vec<&str>> = rows.iter().filter(|r| !r[7].is_empty()).collect();
        assert_eq!(listed.len(), sheets.iter().map(|s| s.pieces.len()).sum::<usize>());
        assert!(rows.iter().all(|r| r.len() == 13), "every row has every column");
    }
}
