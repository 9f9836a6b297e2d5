//! FDCAN1 as the firmware's [`Bus`]: 1 Mbit/s nominal / 5 Mbit/s data, every frame FD with
//! bit-rate switch, acceptance filters from the protocol's ID table, bus-off as `LinkDown`.
//!
//! The driver is embassy-stm32's buffered FD mode: its FDCAN1_IT0 handler moves received
//! frames from the controller's FIFOs into [`RX_FRAMES`] and queued frames from
//! [`TX_FRAMES`] into the transmit FIFO, so the node's non-blocking `send`/`receive` only
//! touch the channels.

use auv_board_support::bit_timing::{FdTiming, TimingError, VEHICLE_BUS};
use auv_board_support::filters::{self, TooManyFilters};
use auv_board_support::header::TxHeader;
use auv_bus::{Bus, BusError, Frame};
use auv_node::Node;
use core::num::{NonZeroU8, NonZeroU16};
use embassy_stm32::can::config::{
    DataBitTiming, FrameTransmissionConfig, GlobalFilter, NominalBitTiming, TxBufferMode,
};
use embassy_stm32::can::enums::BusErrorMode;
use embassy_stm32::can::filter::{Action, FilterType, StandardFilter};
use embassy_stm32::can::frame::{FdFrame, Header};
use embassy_stm32::can::{
    BufferedCanFd, BufferedFdCanReceiver, BufferedFdCanSender, CanConfigurator, OperatingMode,
    RxFdBuf, TxFdBuf,
};
use embassy_stm32::pac;
use embedded_can::{Id, StandardId};
use static_cell::StaticCell;

use crate::clocks::FDCAN_KERNEL_HZ;

/// Frames the transmit channel holds (the node's outbox holds 8).
pub const TX_DEPTH: usize = 8;
/// Frames the receive channel holds between two steps.
pub const RX_DEPTH: usize = 16;

/// The transmit channel.
static TX_FRAMES: StaticCell<TxFdBuf<TX_DEPTH>> = StaticCell::new();
/// The receive channel.
static RX_FRAMES: StaticCell<RxFdBuf<RX_DEPTH>> = StaticCell::new();

/// Why FDCAN1 was not started.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum CanSetupError {
    /// The kernel clock gives no exact timing for the vehicle bus.
    Timing(TimingError),
    /// A timing value outside the driver's types (cannot happen for a solved timing).
    Encoding,
    /// The ID table needs more filter elements than the controller has.
    Filters(TooManyFilters),
    /// The channels were already taken (FDCAN1 set up twice).
    AlreadyStarted,
    /// The controller did not enter or leave configuration mode.
    ModeChange,
}

/// FDCAN1 as a [`Bus`].
pub struct FdcanBus {
    can: BufferedCanFd<'static, TX_DEPTH, RX_DEPTH>,
    tx: BufferedFdCanSender,
    rx: BufferedFdCanReceiver,
}

/// Configures `can` for the vehicle bus and the node `node`, and starts it.
///
/// # Errors
/// [`CanSetupError`] when the timing, the filters or the channels cannot be had.
pub fn start(mut can: CanConfigurator<'static>, node: &Node) -> Result<FdcanBus, CanSetupError> {
    let timing = VEHICLE_BUS
        .timing(FDCAN_KERNEL_HZ)
        .map_err(CanSetupError::Timing)?;
    let config = can
        .config()
        .set_nominal_bit_timing(nominal(&timing)?)
        .set_data_bit_timing(data(&timing)?)
        .set_frame_transmit(FrameTransmissionConfig::AllowFdCanAndBRS)
        // Status before ActuatorFrame, as the node queues them (a priority queue would send
        // the lower ID first).
        .set_tx_buffer_mode(TxBufferMode::Fifo)
        .set_global_filter(GlobalFilter::reject_all())
        .set_automatic_bus_off_recovery(true);
    can.set_config(config);
    let ranges = filters::receive_filters(node.config().node).map_err(CanSetupError::Filters)?;
    let mut elements = [StandardFilter::disable(); filters::MAX_FILTERS];
    for (element, range) in elements.iter_mut().zip(&ranges) {
        let (Some(from), Some(to)) = (StandardId::new(range.first), StandardId::new(range.last))
        else {
            return Err(CanSetupError::Encoding);
        };
        *element = StandardFilter {
            filter: FilterType::Range { from, to },
            action: Action::StoreInFifo0,
        };
    }
    can.properties().set_standard_filters(&elements);
    let tx_frames = TX_FRAMES
        .try_init(TxFdBuf::new())
        .ok_or(CanSetupError::AlreadyStarted)?;
    let rx_frames = RX_FRAMES
        .try_init(RxFdBuf::new())
        .ok_or(CanSetupError::AlreadyStarted)?;
    let can = can.start(OperatingMode::NormalOperationMode);
    enable_delay_compensation(timing.tdc_offset)?;
    let can = can.buffered_fd(tx_frames, rx_frames);
    let tx = can.writer();
    let rx = can.reader();
    defmt::info!(
        "fdcan1: {} Hz kernel, nominal {}, data {}, TDC offset {}, {} filter ranges",
        FDCAN_KERNEL_HZ,
        timing.nominal,
        timing.data,
        timing.tdc_offset,
        ranges.len()
    );
    Ok(FdcanBus { can, tx, rx })
}

fn nonzero8(value: u16) -> Result<NonZeroU8, CanSetupError> {
    u8::try_from(value)
        .ok()
        .and_then(NonZeroU8::new)
        .ok_or(CanSetupError::Encoding)
}

fn nonzero16(value: u16) -> Result<NonZeroU16, CanSetupError> {
    NonZeroU16::new(value).ok_or(CanSetupError::Encoding)
}

fn nominal(timing: &FdTiming) -> Result<NominalBitTiming, CanSetupError> {
    Ok(NominalBitTiming {
        prescaler: nonzero16(timing.nominal.prescaler)?,
        seg1: nonzero8(timing.nominal.seg1)?,
        seg2: nonzero8(timing.nominal.seg2)?,
        sync_jump_width: nonzero8(timing.nominal.sjw)?,
    })
}

fn data(timing: &FdTiming) -> Result<DataBitTiming, CanSetupError> {
    Ok(DataBitTiming {
        // embassy-stm32 0.6 does not program TDC on the G4: see enable_delay_compensation.
        transceiver_delay_compensation: true,
        prescaler: nonzero16(timing.data.prescaler)?,
        seg1: nonzero8(timing.data.seg1)?,
        seg2: nonzero8(timing.data.seg2)?,
        sync_jump_width: nonzero8(timing.data.sjw)?,
    })
}

/// Reads of CCCR.INIT before giving up on a mode change (it follows after the frame on the
/// bus, if any, ends: well under a millisecond; a million reads take several at 170 MHz).
const MODE_CHANGE_READS: u32 = 1_000_000;

/// Turns on transmitter delay compensation (DBTP.TDC, TDCR.TDCO), which embassy-stm32 0.6
/// leaves off on the G4: at 5 Mbit/s a bit is 200 ns, less than a transceiver's loop
/// delay, so without it the controller sees its own data-phase bits late and errors out.
/// Both registers are writable only in configuration mode (INIT and CCE).
fn enable_delay_compensation(offset: u16) -> Result<(), CanSetupError> {
    let regs = pac::FDCAN1;
    let offset = u8::try_from(offset).map_err(|_| CanSetupError::Encoding)?;
    let init_is =
        |wanted: bool| (0..MODE_CHANGE_READS).any(|_| regs.cccr().read().init() == wanted);
    regs.cccr().modify(|w| w.set_init(true));
    if !init_is(true) {
        return Err(CanSetupError::ModeChange);
    }
    regs.cccr().modify(|w| w.set_cce(true));
    regs.tdcr().write(|w| {
        w.set_tdco(offset);
        w.set_tdcf(0);
    });
    regs.dbtp().modify(|w| w.set_tdc(true));
    // Clearing INIT leaves configuration mode (CCE clears with it).
    regs.cccr().modify(|w| w.set_init(false));
    if init_is(false) {
        Ok(())
    } else {
        Err(CanSetupError::ModeChange)
    }
}

impl FdcanBus {
    fn link_down(&self) -> bool {
        matches!(self.can.properties().bus_error_mode(), BusErrorMode::BusOff)
    }
}

impl Bus for FdcanBus {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        if self.link_down() {
            return Err(BusError::LinkDown);
        }
        let header = TxHeader::of(frame);
        let id = StandardId::new(header.id).ok_or(BusError::Unsupported)?;
        let header = Header::new_fd(Id::Standard(id), header.len, false, header.brs);
        let frame = FdFrame::new(header, frame.payload()).map_err(|_| BusError::Unsupported)?;
        self.tx.try_write(frame).map_err(|_| BusError::WouldBlock)
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        if self.link_down() {
            return Err(BusError::LinkDown);
        }
        match self.rx.try_receive() {
            Err(_) => Err(BusError::WouldBlock),
            // A protocol error the controller reported (stuff, form, CRC, ...): transient.
            Ok(Err(_)) => Err(BusError::Other),
            Ok(Ok(envelope)) => {
                let (frame, _) = envelope.parts();
                let header = frame.header();
                match header.id() {
                    Id::Standard(id) if !header.rtr() => {
                        Frame::new(id.as_raw(), frame.data()).ok_or(BusError::Unsupported)
                    }
                    _ => Err(BusError::Unsupported),
                }
            }
        }
    }
}
