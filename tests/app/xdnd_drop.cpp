// Drops a file on an X11 window the way a file manager does: a real XDND (version 5) drag source, so the app
// receives it through its toolkit's own drop handling (GLFW's drop callback). xdotool cannot drag files.
//   xdnd_drop WINDOW_ID X Y PATH   (X Y: the drop point in root coordinates)
// Exit 0 when the target accepted and finished the drop, 1 otherwise.
#include <X11/Xatom.h>
#include <X11/Xlib.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

std::string file_uri(const std::string& path) {
  std::string out = "file://";
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out + "\r\n";
}

struct Atoms {
  Atom aware, enter, position, status, drop, finished, selection, copy, uri_list;
  explicit Atoms(Display* d)
      : aware(XInternAtom(d, "XdndAware", False)),
        enter(XInternAtom(d, "XdndEnter", False)),
        position(XInternAtom(d, "XdndPosition", False)),
        status(XInternAtom(d, "XdndStatus", False)),
        drop(XInternAtom(d, "XdndDrop", False)),
        finished(XInternAtom(d, "XdndFinished", False)),
        selection(XInternAtom(d, "XdndSelection", False)),
        copy(XInternAtom(d, "XdndActionCopy", False)),
        uri_list(XInternAtom(d, "text/uri-list", False)) {}
};

void send(Display* d, Window target, Atom type, long l0, long l1, long l2, long l3, long l4) {
  XEvent e{};
  e.xclient.type = ClientMessage;
  e.xclient.display = d;
  e.xclient.window = target;
  e.xclient.message_type = type;
  e.xclient.format = 32;
  e.xclient.data.l[0] = l0;
  e.xclient.data.l[1] = l1;
  e.xclient.data.l[2] = l2;
  e.xclient.data.l[3] = l3;
  e.xclient.data.l[4] = l4;
  XSendEvent(d, target, False, NoEventMask, &e);
  XFlush(d);
}

// Waits up to 5 s for a ClientMessage of `type`, answering selection requests for the URI list meanwhile.
bool await(Display* d, const Atoms& atoms, Atom type, const std::string& uri, XEvent& out) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    if (XPending(d) == 0) {
      struct timespec pause {
        0, 5'000'000
      };
      nanosleep(&pause, nullptr);
      continue;
    }
    XEvent e;
    XNextEvent(d, &e);
    if (e.type == SelectionRequest) {
      const XSelectionRequestEvent& r = e.xselectionrequest;
      XEvent reply{};
      reply.xselection.type = SelectionNotify;
      reply.xselection.display = d;
      reply.xselection.requestor = r.requestor;
      reply.xselection.selection = r.selection;
      reply.xselection.target = r.target;
      reply.xselection.time = r.time;
      reply.xselection.property = None;
      if (r.target == atoms.uri_list) {
        XChangeProperty(d, r.requestor, r.property, r.target, 8, PropModeReplace,
                        reinterpret_cast<const unsigned char*>(uri.data()), static_cast<int>(uri.size()));
        reply.xselection.property = r.property;
      }
      XSendEvent(d, r.requestor, False, NoEventMask, &reply);
      XFlush(d);
    } else if (e.type == ClientMessage && e.xclient.message_type == type) {
      out = e;
      return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: xdnd_drop WINDOW_ID X Y PATH\n");
    return 2;
  }
  Display* d = XOpenDisplay(nullptr);
  if (d == nullptr) {
    std::fprintf(stderr, "xdnd_drop: cannot open the display\n");
    return 1;
  }
  const Atoms atoms(d);
  const Window target = std::strtoul(argv[1], nullptr, 0);
  const long x = std::strtol(argv[2], nullptr, 10), y = std::strtol(argv[3], nullptr, 10);
  const std::string uri = file_uri(argv[4]);
  const Window source = XCreateSimpleWindow(d, DefaultRootWindow(d), 0, 0, 1, 1, 0, 0, 0);
  XSetSelectionOwner(d, atoms.selection, source, CurrentTime);

  const long source_id = static_cast<long>(source);
  send(d, target, atoms.enter, source_id, 5L << 24, static_cast<long>(atoms.uri_list), 0, 0);
  send(d, target, atoms.position, source_id, 0, (x << 16) | y, CurrentTime, static_cast<long>(atoms.copy));
  XEvent status;
  if (!await(d, atoms, atoms.status, uri, status) || (status.xclient.data.l[1] & 1) == 0) {
    std::fprintf(stderr, "xdnd_drop: the window did not accept a text/uri-list drop\n");
    return 1;
  }
  send(d, target, atoms.drop, source_id, 0, CurrentTime, 0, 0);
  XEvent finished;
  const bool ok = await(d, atoms, atoms.finished, uri, finished);
  if (!ok) std::fprintf(stderr, "xdnd_drop: the window did not finish the drop\n");
  XDestroyWindow(d, source);
  XCloseDisplay(d);
  return ok ? 0 : 1;
}
