// The motion's pictures written off the render loop: a PNG of a 4x-MSAA
// 1280x720 frame costs about 39 ms of encoding, more than a whole frame's
// budget at 30 frames/s, so one thread encodes while the loop renders on.
//
// A small ring of picture buffers, each sized once (reserved up front):
// submit() swaps the loop's picture with a free one, so no pixels are copied
// and the loop allocates nothing a frame (the encoder's own buffers are
// stb's, on the writer thread). The loop waits only when every buffer is
// still queued, and the time it waited is counted. A write that fails is
// kept, never dropped: the next submit() returns it (so the run stops at
// once) and finish() returns every failure after writing the rest.
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gregfold/result.h>

#include "image_io.h"

namespace shoulder {

struct FrameWriterStats {
    int written = 0;
    int waits = 0;           // submits that found every buffer queued
    double waited_ms = 0.0;  // the loop's time spent in those
    double finish_ms = 0.0;  // finish(): the queue's remaining writes after the loop
};

class FrameWriter {
public:
    // `buffers` pictures (at least 1) of `width` x `height` RGBA reserved now.
    FrameWriter(std::filesystem::path folder, std::size_t buffers, std::uint32_t width, std::uint32_t height);
    ~FrameWriter(); // finish() if it was not called
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;

    // Queues `picture` to be written as folder/frame_NNN.png (NNN: `frame`)
    // and hands back in `picture` a free buffer of the same capacity. Errors:
    // a write that failed earlier (then nothing is queued), or finish() called.
    gregfold::Status submit(int frame, gregfold::headless::Image& picture);

    // Writes what is queued, joins the thread; returns every failed write
    // (one Error naming each file and why), or success. Idempotent.
    gregfold::Status finish();

    const FrameWriterStats& stats() const { return stats_; }

private:
    struct Slot {
        gregfold::headless::Image picture;
        int frame = 0;
    };
    void run();

    std::filesystem::path folder_;
    std::vector<Slot> slots_;
    std::vector<std::size_t> free_, queued_; // slot indices; queued_ in submit order (front first)
    std::mutex mutex_;
    std::condition_variable changed_;
    bool stopping_ = false, finished_ = false;
    std::vector<std::string> failures_; // one message a failed write
    std::size_t failures_reported_ = 0;
    FrameWriterStats stats_;
    std::thread thread_;
};

} // namespace shoulder
