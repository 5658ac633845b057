// A host's job system in miniature, for the tests of ConnectPlan::parallel_for:
// threads made up front and nothing allocated per run; the workers and the
// caller take each run's tasks one at a time.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include <gregfold/network.h>

namespace gregfold::test {

class TestPool {
public:
    explicit TestPool(int workers) {
        for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
    }
    ~TestPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : threads_) t.join();
    }
    ParallelFor parallel_for() { return {&TestPool::run, this}; }
    std::atomic<int> runs{0}; // calls of run

private:
    static void run(void* host, std::size_t count, ParallelFor::Task task, void* data) {
        TestPool& pool = *static_cast<TestPool*>(host);
        std::unique_lock<std::mutex> lock(pool.mutex_);
        pool.task_ = task;
        pool.data_ = data;
        pool.count_ = count;
        pool.next_ = pool.done_ = 0;
        ++pool.job_;
        ++pool.runs;
        pool.wake_.notify_all();
        pool.drain(lock);
        pool.finished_.wait(lock, [&] { return pool.done_ == pool.count_; });
    }
    void drain(std::unique_lock<std::mutex>& lock) {
        while (next_ < count_) {
            const std::size_t i = next_++;
            lock.unlock();
            task_(data_, i);
            lock.lock();
            if (++done_ == count_) finished_.notify_all();
        }
    }
    void work() {
        std::unique_lock<std::mutex> lock(mutex_);
        std::uint64_t seen = 0;
        for (;;) {
            wake_.wait(lock, [&] { return stop_ || job_ != seen; });
            if (stop_) return;
            seen = job_;
            drain(lock);
        }
    }
    std::vector<std::thread> threads_;
    std::mutex mutex_;
    std::condition_variable wake_, finished_;
    ParallelFor::Task task_ = nullptr;
    void* data_ = nullptr;
    std::size_t count_ = 0, next_ = 0, done_ = 0;
    std::uint64_t job_ = 0;
    bool stop_ = false;
};

} // namespace gregfold::test
