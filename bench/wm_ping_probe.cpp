// How long a window takes to answer _NET_WM_PING (the window manager's "is it responding?"): a
// probe for the GUI thread's blocks as a user's desktop sees them (docs/performance-studies.md,
// issue 27 item 6). Not a test: run by hand under an X server with a window manager (Xvfb and
// openbox).
//
//   hs_wm_ping_probe --pid PID [--interval-ms 5] [--seconds 60] [--log FILE]
//
// Finds the top-level window of process PID (_NET_WM_PID among the window manager's
// _NET_CLIENT_LIST, waiting for it to appear), then sends it a _NET_WM_PING, waits for the reply
// (which Qt sends from its GUI thread, to the root window), waits --interval-ms, and pings again:
// one ping in flight at a time, so a blocked GUI thread shows as one long reply. Each reply is
// logged as "<CLOCK_MONOTONIC seconds at the send> <reply time in ms>"; at the end (the window
// gone, --seconds over, or SIGINT/SIGTERM) the count, the median, the 99th percentile and the
// longest reply go to stdout.
#include <xcb/xcb.h>

#include <poll.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

volatile sig_atomic_t g_stop = 0;

double now()
{
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

xcb_atom_t atom(xcb_connection_t* c, const char* name)
{
    xcb_intern_atom_reply_t* r =
        xcb_intern_atom_reply(c, xcb_intern_atom(c, 0, static_cast<uint16_t>(std::strlen(name)), name), nullptr);
    const xcb_atom_t a = r ? r->atom : static_cast<xcb_atom_t>(XCB_ATOM_NONE);
    std::free(r);
    return a;
}

std::vector<uint32_t> cardinals(xcb_connection_t* c, xcb_window_t w, xcb_atom_t property, xcb_atom_t type)
{
    std::vector<uint32_t> out;
    xcb_get_property_reply_t* r =
        xcb_get_property_reply(c, xcb_get_property(c, 0, w, property, type, 0, 4096), nullptr);
    if (r && r->format == 32) {
        const auto* v = static_cast<const uint32_t*>(xcb_get_property_value(r));
        out.assign(v, v + xcb_get_property_value_length(r) / 4);
    }
    std::free(r);
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    long pid = 0;
    int intervalMs = 5;
    double seconds = 60;
    const char* logPath = nullptr;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string arg = argv[i];
        if (arg == "--pid")
            pid = std::atol(argv[i + 1]);
        else if (arg == "--interval-ms")
            intervalMs = std::atoi(argv[i + 1]);
        else if (arg == "--seconds")
            seconds = std::atof(argv[i + 1]);
        else if (arg == "--log")
            logPath = argv[i + 1];
    }
    if (pid <= 0) {
        std::fprintf(stderr, "usage: hs_wm_ping_probe --pid PID [--interval-ms 5] [--seconds 60] [--log FILE]\n");
        return 2;
    }
    signal(SIGINT, [](int) { g_stop = 1; });
    signal(SIGTERM, [](int) { g_stop = 1; });
    int screenNumber = 0;
    xcb_connection_t* c = xcb_connect(nullptr, &screenNumber);
    if (xcb_connection_has_error(c)) {
        std::fprintf(stderr, "hs_wm_ping_probe: cannot open the display\n");
        return 2;
    }
    xcb_screen_iterator_t it = xcb_setup_roots_iterator(xcb_get_setup(c));
    for (int k = 0; k < screenNumber; ++k)
        xcb_screen_next(&it);
    const xcb_window_t root = it.data->root;
    const xcb_atom_t clientList = atom(c, "_NET_CLIENT_LIST");
    const xcb_atom_t wmPid = atom(c, "_NET_WM_PID");
    const xcb_atom_t protocols = atom(c, "WM_PROTOCOLS");
    const xcb_atom_t ping = atom(c, "_NET_WM_PING");
    // The replies go to the root window: Qt's with StructureNotify | SubstructureRedirect, the
    // EWMH's example with SubstructureNotify | SubstructureRedirect (the window manager holds the
    // redirect).
    const uint32_t mask = XCB_EVENT_MASK_STRUCTURE_NOTIFY | XCB_EVENT_MASK_SUBSTRUCTURE_NOTIFY;
    xcb_change_window_attributes(c, root, XCB_CW_EVENT_MASK, &mask);
    xcb_flush(c);

    const double start = now();
    xcb_window_t window = 0;
    while (!window && !g_stop && now() - start < seconds) {
        for (uint32_t w : cardinals(c, root, clientList, XCB_ATOM_WINDOW)) {
            const std::vector<uint32_t> p = cardinals(c, w, wmPid, XCB_ATOM_CARDINAL);
            if (!p.empty() && static_cast<long>(p[0]) == pid) {
                const std::vector<uint32_t> prot = cardinals(c, w, protocols, XCB_ATOM_ATOM);
                if (std::find(prot.begin(), prot.end(), ping) != prot.end()) {
                    window = w;
                    break;
                }
            }
        }
        if (!window)
            poll(nullptr, 0, 20);
    }
    if (!window) {
        std::fprintf(stderr, "hs_wm_ping_probe: no window of process %ld that answers _NET_WM_PING\n", pid);
        return 1;
    }
    std::fprintf(stderr, "hs_wm_ping_probe: pinging window 0x%x of process %ld\n", window, pid);
    FILE* log = logPath ? std::fopen(logPath, "w") : nullptr;

    std::vector<double> replies;
    double longest = 0, longestAt = 0;
    uint32_t stamp = 0x40000000;
    bool gone = false;
    while (!g_stop && !gone && now() - start < seconds) {
        xcb_client_message_event_t event{};
        event.response_type = XCB_CLIENT_MESSAGE;
        event.format = 32;
        event.window = window;
        event.type = protocols;
        event.data.data32[0] = ping;
        event.data.data32[1] = ++stamp;
        event.data.data32[2] = window;
        xcb_send_event(c, 0, window, XCB_EVENT_MASK_NO_EVENT, reinterpret_cast<const char*>(&event));
        xcb_flush(c);
        const double sent = now();
        bool answered = false;
        while (!answered && !g_stop && !gone) {
            pollfd fd{xcb_get_file_descriptor(c), POLLIN, 0};
            poll(&fd, 1, 200);
            while (xcb_generic_event_t* e = xcb_poll_for_event(c)) {
                const uint8_t type = e->response_type & 0x7f;
                if (type == XCB_CLIENT_MESSAGE) {
                    const auto* m = reinterpret_cast<const xcb_client_message_event_t*>(e);
                    if (m->window == root && m->data.data32[0] == ping && m->data.data32[1] == stamp)
                        answered = true;
                } else if (type == XCB_DESTROY_NOTIFY) {
                    if (reinterpret_cast<const xcb_destroy_notify_event_t*>(e)->window == window)
                        gone = true;
                }
                std::free(e);
            }
            if (xcb_connection_has_error(c))
                gone = true;
        }
        if (!answered)
            break;
        const double ms = 1e3 * (now() - sent);
        replies.push_back(ms);
        if (ms > longest) {
            longest = ms;
            longestAt = sent;
        }
        if (log)
            std::fprintf(log, "%.4f %.2f\n", sent, ms);
        poll(nullptr, 0, intervalMs);
    }
    if (log)
        std::fclose(log);
    xcb_disconnect(c);
    if (replies.empty()) {
        std::printf("no reply\n");
        return 1;
    }
    std::vector<double> sorted = replies;
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
        return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
    };
    std::printf("_NET_WM_PING: %zu replies, median %.2f ms, 99th percentile %.2f ms, longest %.1f ms (sent at "
                "monotonic %.3f s)\n",
                replies.size(), at(0.5), at(0.99), longest, longestAt);
    return 0;
}
