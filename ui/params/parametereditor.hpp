// Turns edits from the parameter panel into undoable parameter snapshots for the running
// simulation: validates the whole set with hs::validate, and pushes one QUndoCommand per edit,
// merging all the moves of one slider drag into one undo step.
//
// The friction order f_s >= f_c (hs::validate's rule, as the CLI's --set applies it): a typed
// value that breaks it is refused with that rule's message, as the CLI refuses it; while a
// friction slider moves, the other friction parameter follows it, and followed() says so.
#pragma once

#include "parameters.hpp"

#include <QObject>
#include <QString>

#include <cstdint>
#include <functional>

class QUndoStack;

namespace hsui {

class ParameterEditor : public QObject {
    Q_OBJECT
public:
    using Getter = std::function<const hs::Parameters&()>;
    using Setter = std::function<void(const hs::Parameters&)>;

    ParameterEditor(Getter current, Setter apply, QUndoStack& stack, QObject* parent = nullptr);

    // A slider move: specIndex into hs::parameterTable(), nondimensional value, drag id (equal ids
    // merge). The friction order is kept by moving the other friction parameter.
    void edit(int specIndex, double value, std::uint64_t dragId);
    // A typed value (its own undo step, id as for edit): applied as it is, or refused; nothing
    // else changes.
    void editTyped(int specIndex, double value, std::uint64_t editId);

    // A whole parameter set at once (a fit's values), one undo step named `what`: applied when the
    // set is valid, else refused (rejected() with specIndex -1); false when nothing changed or refused.
    bool applySet(const hs::Parameters& after, const QString& what);

signals:
    // The edit of specIndex was refused (hs::validate's messages); the current parameters stay.
    void rejected(int specIndex, const QString& message);
    // A slider edit moved another parameter too (followerIndex), for the reason given.
    void followed(int followerIndex, const QString& reason);

private:
    // Validate and push; false when nothing changed or the set was refused.
    bool apply(int specIndex, const hs::Parameters& after, std::uint64_t dragId);

    Getter m_current;
    Setter m_apply;
    QUndoStack& m_stack;
};

} // namespace hsui
