// The session's insides, shared by its three files: the document (session.cpp), playback
// and driving (playing.cpp), and what the robot perceives and shows (looking.cpp).
#pragma once

#include <deque>
#include <optional>
#include <memory>

#include "spbd/demo/recorder.h"
#include "spbd/perception/perception.h"
#include "spbd/program/program.h"
#include "spbd/session/backend.h"
#include "spbd/session/session.h"
#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/edit.h"

namespace spbd::session {

inline constexpr size_t kTraceLinesKept = 200;

class Session::Impl {
 public:
  Impl(Options options, std::unique_ptr<Backend> backend, perception::Perception perception);

  Options options;
  std::unique_ptr<Backend> backend;           // the robot and its world
  robot::Robot& robot() { return backend->robot(); }
  perception::Perception perception;
  perception::Context context;                // for queries outside a playback
  robot::SensorFrame frame;                   // what queries look at
  program::Catalog catalog;

  std::string path;                           // the document's file, "" before a save
  std::string text;                           // the document, exactly as loaded or typed
  std::shared_ptr<const program::CheckResult> checked;  // the document, checked
  struct Undo {
    syntax::TextChange change;
    std::string summary;
  };
  std::vector<Undo> undos;                    // the edits made, last last
  uint64_t version = 0;                       // grows with every recheck (every new text)

  // The playback in progress and the program it runs (the document, or a drive).
  std::shared_ptr<const program::CheckResult> playing;
  std::unique_ptr<runtime::Playback> playback;
  std::function<void(const runtime::TraceEvent&)> sink;
  std::deque<std::string> trace_lines;        // the last ones, for show()
  std::vector<robot::Point2D> trail;          // where the robot went, for render()
  bool transition_seen = false;               // advance(Transition) waits for one
  // A motor state held by a button (hold()), instead of a playback: it ends at `until`.
  struct Held {
    std::string state;
    double until = 0;  // the session's robot time
  };
  std::optional<Held> held;

  // The demonstration being recorded, and the last one recorded.
  struct Demonstration {
    std::unique_ptr<demo::RecordingWriter> writer;
    std::unique_ptr<demo::LiveDriver> driver;
    std::unique_ptr<demo::Recorder> recorder;
    std::string path;
  };
  std::unique_ptr<Demonstration> demo;
  std::optional<demo::Recording> recorded;
  std::string recorded_path;

  Reply advance_demo(const Advance& how, const std::function<bool()>& cancelled);
  Reply drive_demo(const std::string& command, const std::vector<double>& values);

  void recheck();
  // An intention-capture edit applied to the document (edit() and edit_json()).
  Reply apply(const syntax::Edit& edit);
  Reply begin_program(std::shared_ptr<const program::CheckResult> program, const std::string& task,
                      const std::map<std::string, program::Value>& args, const std::string& file_name);
  Reply end_of(const runtime::Result& result);
  // Ends the playback or the hold, if one runs (a demonstration goes on).
  Reply stop_playback();
  Reply advance_held(const Advance& how, const std::function<bool()>& cancelled);
  Reply let_go();  // ends the hold: the robot stops
  void look();
  // A fragment typed by the user, put inside `before` + fragment + `after` to parse it:
  // its diagnostics rendered at the fragment's place in the typed line.
  std::string render_typed(const std::vector<syntax::Diagnostic>& ds, size_t fragment_begin,
                           const std::string& fragment, const TypedAt& at) const;
};

// A reply that did not work; `text` ends with a newline.
Reply failure(std::string text);

// `n` with at most two decimals, no trailing zeros: 1.5, 2, -0.25.
std::string number_text(double n);

}  // namespace spbd::session
