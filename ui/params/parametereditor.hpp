// Turns edits from the parameter panel into undoable parameter snapshots for the running
// simulation: keeps stiction >= coulomb while either is dragged (the other follows), validates
// the whole set with hs::validate, and pushes one QUndoCommand per edit, merging all the moves of
// one slider drag into one undo step.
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

    // specIndex into hs::parameterTable(), nondimensional value, drag id (equal ids merge).
    void edit(int specIndex, double value, std::uint64_t dragId);

    // Keep the friction order f_s >= f_c: the parameter not being edited follows the one that is.
    static void keepFrictionOrder(hs::Parameters& p, const hs::ParamSpec& edited);

signals:
    // The edit was refused (hs::validate's messages); the current parameters stay.
    void rejected(const QString& message);

private:
    Getter m_current;
    Setter m_apply;
    QUndoStack& m_stack;
};

} // namespace hsui
