#include "frame_writer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>

namespace shoulder {

using gregfold::Error;
using gregfold::ErrorCode;
using gregfold::Status;
using Clock = std::chrono::steady_clock;

namespace {

Error failed_writes(const std::vector<std::string>& failures, std::size_t from) {
    std::string message = std::to_string(failures.size() - from) + " picture(s) not written:";
    for (std::size_t i = from; i < failures.size(); ++i) message += " " + failures[i] + (i + 1 < failures.size() ? ";" : "");
    return Error{ErrorCode::io, message};
}

} // namespace

FrameWriter::FrameWriter(std::filesystem::path folder, std::size_t buffers, std::uint32_t width, std::uint32_t height)
    : folder_(std::move(folder)), slots_(std::max<std::size_t>(buffers, 1)) {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
        slots_[i].picture.rgba.reserve(std::size_t(width) * height * 4);
        free_.push_back(i);
    }
    queued_.reserve(slots_.size());
    thread_ = std::thread([this] { run(); });
}

FrameWriter::~FrameWriter() { (void)finish(); }

void FrameWriter::run() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
        if (queued_.empty()) return; // stopping, and everything queued is written
        const std::size_t s = queued_.front();
        queued_.erase(queued_.begin());
        lock.unlock();
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%03d.png", slots_[s].frame);
        const Status written = gregfold::headless::write_png(folder_ / name, slots_[s].picture);
        lock.lock();
        if (written) ++stats_.written;
        else failures_.push_back(written.error().message);
        free_.push_back(s);
        changed_.notify_all();
    }
}

Status FrameWriter::submit(int frame, gregfold::headless::Image& picture) {
    std::unique_lock lock(mutex_);
    if (finished_) return Error{ErrorCode::invalid_argument, "FrameWriter::submit after finish"};
    if (failures_.size() > failures_reported_) {
        const Error e = failed_writes(failures_, failures_reported_);
        failures_reported_ = failures_.size();
        return e;
    }
    if (free_.empty()) {
        const Clock::time_point t0 = Clock::now();
        changed_.wait(lock, [&] { return !free_.empty(); });
        ++stats_.waits;
        stats_.waited_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    const std::size_t s = free_.back();
    free_.pop_back();
    std::swap(slots_[s].picture, picture);
    slots_[s].frame = frame;
    queued_.push_back(s);
    changed_.notify_all();
    return {};
}

Status FrameWriter::finish() {
    const Clock::time_point t0 = Clock::now();
    {
        std::lock_guard lock(mutex_);
        if (finished_) return {};
        finished_ = stopping_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
    stats_.finish_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (failures_.empty()) return {};
    return failed_writes(failures_, 0);
}

} // namespace shoulder
