// Undoable parameter edits (see parametereditor.hpp).
#include "params/parametereditor.hpp"

#include "qtext.hpp"

#include <QStringList>
#include <QUndoCommand>
#include <QUndoStack>

#include <optional>

namespace hsui {

namespace {

// One parameter change: the whole set before and after. Commands with the same drag id merge, so
// a slider drag is one step.
class ParameterCommand : public QUndoCommand {
public:
    ParameterCommand(ParameterEditor::Setter apply, hs::Parameters before, hs::Parameters after, std::uint64_t dragId,
                     const QString& text)
        : QUndoCommand(text), m_apply(std::move(apply)), m_before(before), m_after(after), m_dragId(dragId)
    {
    }

    int id() const override { return 1; }
    bool mergeWith(const QUndoCommand* other) override
    {
        const auto* next = static_cast<const ParameterCommand*>(other);
        if (next->m_dragId != m_dragId)
            return false;
        m_after = next->m_after;
        return true;
    }
    void redo() override { m_apply(m_after); }
    void undo() override { m_apply(m_before); }

private:
    ParameterEditor::Setter m_apply;
    hs::Parameters m_before;
    hs::Parameters m_after;
    std::uint64_t m_dragId;
};

// hs::validate's messages of a set, one a line; none when the set is valid.
std::optional<QString> validationProblems(const hs::Parameters& p)
{
    const std::vector<std::string> problems = hs::validate(p);
    if (problems.empty())
        return std::nullopt;
    QStringList lines;
    for (const auto& problem : problems)
        lines << QString::fromStdString(problem);
    return lines.join(QLatin1Char('\n'));
}

} // namespace

ParameterEditor::ParameterEditor(Getter current, Setter apply, QUndoStack& stack, QObject* parent)
    : QObject(parent), m_current(std::move(current)), m_apply(std::move(apply)), m_stack(stack)
{
}

void ParameterEditor::edit(int specIndex, double value, std::uint64_t dragId)
{
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(specIndex)];
    hs::Parameters after = m_current();
    hs::setValue(after, spec, value);
    const hs::Parameters unordered = after;
    hs::keepFrictionOrder(after, spec.member);
    if (!apply(specIndex, after, dragId) || after == unordered)
        return;
    // Say which one moved and why: the other friction slider is not the one in the user's hand.
    const auto& stiction = hs::specOf(&hs::Parameters::stiction);
    const auto& coulomb = hs::specOf(&hs::Parameters::coulomb);
    const bool stictionEdited = spec.member == stiction.member;
    const hs::ParamSpec& follower = stictionEdited ? coulomb : stiction;
    const auto table = hs::parameterTable();
    const int followerIndex = static_cast<int>(&follower - table.data());
    emit followed(followerIndex, tr("%1 %2 with %3 to keep %4 >= %5")
                                     .arg(qs(follower.symbol), stictionEdited ? tr("lowered") : tr("raised"),
                                          qs(spec.symbol), qs(stiction.symbol), qs(coulomb.symbol)));
}

void ParameterEditor::editTyped(int specIndex, double value, std::uint64_t editId)
{
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(specIndex)];
    hs::Parameters after = m_current();
    hs::setValue(after, spec, value);
    apply(specIndex, after, editId);
}

bool ParameterEditor::applySet(const hs::Parameters& after, const QString& what)
{
    const hs::Parameters before = m_current();
    if (after == before)
        return false;
    if (const std::optional<QString> problems = validationProblems(after)) {
        emit rejected(-1, tr("%1 not applied: %2").arg(what, *problems));
        return false;
    }
    // Its own step: a drag id no slider uses.
    m_stack.push(new ParameterCommand(m_apply, before, after, ~std::uint64_t{0} - m_stack.count(), what));
    return true;
}

bool ParameterEditor::apply(int specIndex, const hs::Parameters& after, std::uint64_t dragId)
{
    const hs::ParamSpec& spec = hs::parameterTable()[static_cast<std::size_t>(specIndex)];
    const hs::Parameters before = m_current();
    if (after == before)
        return false;
    if (const std::optional<QString> problems = validationProblems(after)) {
        emit rejected(specIndex, tr("%1 not changed: %2").arg(qs(spec.symbol), *problems));
        return false;
    }
    const QString text = QStringLiteral("%1 = %2").arg(qs(spec.symbol), qs(hs::formatValue(after, spec)));
    m_stack.push(new ParameterCommand(m_apply, before, after, dragId, text));
    return true;
}

} // namespace hsui
