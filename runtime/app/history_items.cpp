#include "runtime/app/history_items.h"

#include <algorithm>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "instruments/explore/grid.h"

namespace fovea::runtime::app {

namespace explore = instruments::explore;

models::Expected<explore::ItemTable, std::string> history_items(
    const runtime::SessionView& session, const std::vector<std::string>& signals,
    std::int64_t period_ns) {
    const models::SignalRegistry& registry = session.registry();
    // One end for every ring, read first: samples the engine appends while the rings are
    // read lie after it, so every signal is cut at the same data time.
    const std::int64_t end_ns = session.engine_stats().data_time_ns;
    struct Entry {
        std::int64_t t_ns;
        std::size_t column;
        double value;
    };
    std::vector<explore::GridResampler::Signal> columns;
    std::vector<Entry> entries;
    std::vector<models::Sample> window;
    for (const std::string& name : signals) {
        const auto id = registry.find(name);
        if (!id)
            return models::unexpected(
                fmt::format("no signal '{}' in {}", name, session.project().file.string()));
        if (std::any_of(columns.begin(), columns.end(),
                        [&](const auto& c) { return c.name == name; }))
            continue;  // an axis may repeat; the grid holds it once
        session.model().history(*id).read_window(std::numeric_limits<std::int64_t>::min(), end_ns,
                                                 window);
        for (const models::Sample& s : window) entries.push_back({s.t_ns, columns.size(), s.value});
        columns.push_back({name, registry.info(*id).unit});
    }
    // The resampler takes samples in data order, as the engine delivers them.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const Entry& a, const Entry& b) { return a.t_ns < b.t_ns; });
    explore::GridResampler resampler(std::move(columns), period_ns);
    for (const Entry& e : entries) resampler.add(e.column, e.t_ns, e.value);
    auto grid = std::make_shared<const explore::GridData>(resampler.finish(end_ns));
    auto table = explore::ItemTable::select(std::move(grid), signals);
    if (!table) return models::unexpected(std::move(table.error()));
    if (table->size() == 0)
        return models::unexpected(std::string(
            "no items yet: the history holds no time at which every chosen signal has a value"));
    return std::move(*table);
}

}  // namespace fovea::runtime::app
