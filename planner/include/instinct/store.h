// Two plan-image slots in EEPROM (or any byte-writable memory) that survive
// a reset at any byte of an upload, as bootloaders and littlefs keep theirs.
//
// Each slot is a 10-byte commit record, then room for an image (image.h):
//   'S' 'L', 16-bit sequence number, 16-bit image length, CRC-32 of those
//   six bytes.
// An upload writes the slot that does not hold the newest valid plan: it
// clears that slot's first byte and marks the second 'U', writes the image,
// checks it, then writes the record with the first byte last. Until that last byte the slot's
// record is invalid, so a reset anywhere leaves the previous plan the newest
// valid one. At boot newest() takes the valid slot with the later sequence
// number; a slot is valid when its record and its image's CRC, structure and
// levels check (ImagePlanner::checkImage), so a corrupt or truncated image
// is never run, and each slot refused for it is reported (see valid()).
//
// Storage is the caller's: `using Mem` (how its bytes are read: EepromMem,
// RamMem, ...) and `void write(uint8_t* address, uint8_t value)`, where an
// address is in Mem's address space.
#pragma once
#include "image.h"

namespace instinct {

constexpr uint8_t kSlotRecordBytes = 10;
constexpr uint8_t kSlotMagic0 = 'S', kSlotMagic1 = 'L', kSlotUploading = 'U';

template <class Id, class Storage>
class PlanStore {
 public:
  using Mem = typename Storage::Mem;
  using Image = ImagePlanner<Id, Mem>;

  // Two slots of slotBytes each from `base` (an address in Mem's space).
  PlanStore(Storage& storage, uint8_t* base, uint16_t slotBytes)
      : storage_(storage), base_(base), slotBytes_(slotBytes) {}

  // The largest image a slot holds.
  uint16_t capacity() const { return static_cast<uint16_t>(slotBytes_ - kSlotRecordBytes); }
  const uint8_t* image(uint8_t slot) const { return slotAt(slot) + kSlotRecordBytes; }
  uint16_t length(uint8_t slot) const { return Mem::u16(slotAt(slot) + 4); }
  uint16_t sequence(uint8_t slot) const { return Mem::u16(slotAt(slot) + 2); }

  // Whether the slot holds a plan that may run. A slot that does not is
  // reported (BadImage, ref = the slot) unless its record is erased (every
  // byte 0xFF: never written): a damaged record, an interrupted upload and
  // an image that does not check are all reported.
  bool valid(uint8_t slot, const ProblemSink& problems = ProblemSink()) const {
    const uint8_t* s = slotAt(slot);
    bool erased = true;
    for (uint8_t i = 0; i < kSlotRecordBytes; ++i) erased = erased && Mem::u8(s + i) == 0xFF;
    if (erased) return false;
    const uint16_t n = length(slot);
    if (Mem::u8(s) != kSlotMagic0 || Mem::u8(s + 1) != kSlotMagic1 || !crc32Follows<Mem>(s, 6) ||
        n > capacity() || !Image::checkImage(image(slot), n)) {
      problems(Problem{ProblemCode::BadImage, Kind::Drive, 0, 0, slot});
      return false;
    }
    return true;
  }

  // The slot to run: the valid one with the later sequence number (serial
  // arithmetic, so the numbers may wrap), or -1 when neither is valid.
  int8_t newest(const ProblemSink& problems = ProblemSink()) const {
    const bool a = valid(0, problems), b = valid(1, problems);
    if (a && b) return static_cast<int16_t>(sequence(1) - sequence(0)) > 0 ? 1 : 0;
    return a ? 0 : b ? 1 : -1;
  }

  // Starts an upload of an image of `bytes` bytes into the slot that is not
  // the newest valid one, and makes that slot invalid. False (nothing
  // written) when the image cannot fit.
  bool begin(uint16_t bytes) {
    if (bytes > capacity()) return false;
    const int8_t current = newest();
    target_ = current == 0 ? 1 : 0;
    nextSequence_ = static_cast<uint16_t>(current < 0 ? 1 : sequence(static_cast<uint8_t>(current)) + 1);
    uploadBytes_ = bytes;
    // Invalid from the first byte; then marked, so that an upload cut short
    // is seen (and reported) even in a slot that was never written.
    storage_.write(slotAt(target_), 0xFF);
    storage_.write(slotAt(target_) + 1, kSlotUploading);
    return true;
  }
  // Byte `at` of the image being uploaded (at < the bytes given to begin).
  void write(uint16_t at, uint8_t value) {
    if (at < uploadBytes_) storage_.write(const_cast<uint8_t*>(image(target_)) + at, value);
  }
  // Checks the uploaded image and, when it is a plan that may run, commits it:
  // it becomes the newest. Otherwise (problems reported) the slot stays
  // invalid and the previous plan stays the newest.
  bool commit(const ProblemSink& problems = ProblemSink()) {
    if (!Image::checkImage(image(target_), uploadBytes_, problems)) return false;
    uint8_t r[kSlotRecordBytes] = {kSlotMagic0, kSlotMagic1, static_cast<uint8_t>(nextSequence_),
                                   static_cast<uint8_t>(nextSequence_ >> 8), static_cast<uint8_t>(uploadBytes_),
                                   static_cast<uint8_t>(uploadBytes_ >> 8)};
    storeCrc32(r + 6, crc32Of<RamMem>(r, 6));
    uint8_t* s = slotAt(target_);
    for (uint8_t i = 1; i < kSlotRecordBytes; ++i) storage_.write(s + i, r[i]);
    storage_.write(s, r[0]);  // last: the record is valid from this byte on
    return true;
  }
  uint8_t uploadSlot() const { return target_; }

 private:
  Storage& storage_;
  uint8_t* base_;
  uint16_t slotBytes_;
  uint8_t target_ = 0;
  uint16_t nextSequence_ = 1;
  uint16_t uploadBytes_ = 0;

  uint8_t* slotAt(uint8_t slot) const { return base_ + (slot ? slotBytes_ : 0); }
};

}  // namespace instinct
