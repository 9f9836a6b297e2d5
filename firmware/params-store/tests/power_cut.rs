//! A power cut at every operation of a save leaves the old table or the new one, whole.
#![allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)] // small test sizes and values

mod support;

use auv_params_store::{ParamStore, Table};
use support::{CutFlash, PAGE};

/// Pages of the test range (what the autopilot reserves: 4 × 2 KiB).
const PAGES: usize = 4;
/// Entries per table: the autopilot's parameter count.
const ENTRIES: u16 = 31;

fn table(generation: u32) -> Vec<(u16, f32)> {
    (0..ENTRIES)
        .map(|i| (101 + i, generation as f32 * 100.0 + f32::from(i)))
        .collect()
}

fn open(flash: CutFlash) -> ParamStore<CutFlash> {
    ParamStore::open(flash, 0..(PAGES * PAGE) as u32).unwrap()
}

fn load(flash: &CutFlash) -> Table {
    open(flash.reboot()).load_blocking().unwrap()
}

/// The flash after `saves` complete saves of tables 1..=saves.
fn after_saves(saves: u32) -> CutFlash {
    let mut store = open(CutFlash::new(PAGES));
    store.load_blocking().unwrap();
    for generation in 1..=saves {
        assert_eq!(store.save_blocking(&table(generation)), Ok(generation));
    }
    store.into_flash().reboot()
}

/// Operations of one complete save from `flash`.
fn save_ops(flash: &CutFlash, generation: u32) -> u64 {
    let mut store = open(flash.reboot());
    store.load_blocking().unwrap();
    assert_eq!(store.save_blocking(&table(generation)), Ok(generation));
    store.into_flash().ops
}

#[test]
fn every_cut_point_of_a_save_boots_to_the_old_or_the_new_table_whole() {
    let (mut kept_old, mut got_new, mut cuts) = (0, 0, 0);
    // From an empty store through more than one lap of the 4 pages (page changes and the
    // erases they need fall inside some of these saves).
    for before in 0..=45_u32 {
        let flash = after_saves(before);
        let old = load(&flash);
        assert_eq!(old.generation, before);
        let new = before + 1;
        let total = save_ops(&flash, new);
        for budget in 0..total {
            cuts += 1;
            let mut cut = flash.reboot();
            cut.budget = Some(budget);
            let mut store = open(cut);
            store.load_blocking().unwrap();
            assert!(
                store.save_blocking(&table(new)).is_err(),
                "cut at {budget} of {total}"
            );
            let after_cut = store.into_flash().reboot();
            let booted = load(&after_cut);
            let expected_entries = |generation| {
                if generation == 0 {
                    Vec::new()
                } else {
                    table(generation)
                }
            };
            match booted.generation {
                g if g == before => {
                    assert_eq!(
                        booted.entries.as_slice(),
                        expected_entries(before).as_slice()
                    );
                    kept_old += 1;
                }
                g if g == new => {
                    assert_eq!(booted.entries.as_slice(), table(new).as_slice());
                    got_new += 1;
                }
                g => panic!("generation {g} after a cut at {budget} of {total} (old {before})"),
            }
            // And the store goes on: the next save after the cut is complete.
            let mut store = open(after_cut);
            let loaded = store.load_blocking().unwrap();
            let next = loaded.generation + 1;
            assert_eq!(
                store.save_blocking(&table(next)),
                Ok(next),
                "after a cut at {budget}"
            );
            let flash = store.into_flash();
            assert_eq!(load(&flash).entries.as_slice(), table(next).as_slice());
        }
    }
    // Measured: every cut before the save returned kept the old table (the item is valid
    // only once its last double word is written); a store that showed the new table early
    // would still pass, one that showed anything else would not.
    assert_eq!(kept_old + got_new, cuts);
    assert!(cuts > 1000, "{cuts}");
    println!("{cuts} cut points: {kept_old} booted the old table, {got_new} the new one");
}

#[test]
fn a_complete_save_reads_back_after_a_reboot() {
    let flash = after_saves(3);
    let table3 = load(&flash);
    assert_eq!(table3.generation, 3);
    assert_eq!(table3.entries.as_slice(), table(3).as_slice());
    assert_eq!(
        open(flash.reboot()).generation(),
        0,
        "nothing read before load"
    );
}

/// Saves `saves` tables on `pages` pages; (erases per page, double words written).
fn wear(pages: usize, saves: u32) -> (Vec<u32>, u64) {
    let range = 0..(pages * PAGE) as u32;
    let mut store = ParamStore::open(CutFlash::new(pages), range.clone()).unwrap();
    store.load_blocking().unwrap();
    for generation in 1..=saves {
        store.save_blocking(&table(generation)).unwrap();
    }
    let flash = store.into_flash();
    let mut reopened = ParamStore::open(flash.reboot(), range).unwrap();
    assert_eq!(reopened.load_blocking().unwrap().generation, saves);
    (flash.erases, flash.word_writes)
}

#[test]
fn wear_and_capacity_figures() {
    let saves = 2000_u32;
    for pages in [PAGES, 2 * PAGES] {
        let (per_page, word_writes) = wear(pages, saves);
        let erases: u32 = per_page.iter().sum();
        let most = *per_page.iter().max().unwrap();
        let least = *per_page.iter().min().unwrap();
        // Pages are used in turn: wear is even within one erase.
        assert!(most - least <= 1, "{per_page:?}");
        let saves_per_erase = f64::from(saves) / f64::from(erases);
        let words_per_save = word_writes as f64 / f64::from(saves);
        let lifetime = 10_000.0 * f64::from(saves) / f64::from(most);
        println!(
            "{saves} saves of {ENTRIES} entries on {pages} pages: {erases} erases \
             ({per_page:?} per page), {saves_per_erase:.2} saves per erase, \
             {words_per_save:.1} double words per save, \
             {lifetime:.0} saves before a page reaches 10k cycles"
        );
        assert!(saves_per_erase > 5.0, "{saves_per_erase}");
    }
}
